// A small serial HDF5 file of named datasets, written whole (temp + rename)
// through the HDF5 C API with every call checked (deal.II's HDF5 wrappers
// check their writes only in Debug builds).
#ifndef clbc_io_hdf5_file_h
#define clbc_io_hdf5_file_h

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace clbc::io
{
  struct H5Dataset
  {
    std::string name;
    /// rows x columns (columns 1: a plain array)
    std::size_t                                                   columns = 1;
    std::variant<std::vector<double>, std::vector<std::uint32_t>> data;
  };

  /// Writes `path` on this process alone; throws std::runtime_error naming
  /// the file. Empty datasets are allowed.
  void
  write_hdf5_file(const std::string            &path,
                  const std::vector<H5Dataset> &datasets);
} // namespace clbc::io

#endif
