// A parallel HDF5 file (the HDF5 C API with MPI-IO, Debian's
// libhdf5-openmpi) holding named attributes, strings and tables of rows
// distributed over the ranks, with every HDF5 call checked (deal.II's HDF5
// wrappers check their writes only in Debug builds): checkpoints, and the
// crack surface's heavy data (on MPI_COMM_SELF).
//
// Every call is collective unless said otherwise: all ranks make the same
// calls in the same order with the same names (and, for attributes and
// strings, the same values). Errors never throw halfway: the first one is
// recorded, the later calls do nothing (so no rank leaves the others in a
// collective), and agreed_error() makes the outcome every rank's.
#ifndef clbc_io_hdf5_file_h
#define clbc_io_hdf5_file_h

#include <cstdint>
#include <functional>
#include <mpi.h>
#include <string>
#include <vector>

namespace clbc::io
{
  class Hdf5File
  {
  public:
    enum class Mode
    {
      create, // truncates an existing file
      read
    };

    /// Opens `path` on `comm` (MPI_COMM_SELF for one rank alone).
    Hdf5File(const std::string &path, Mode mode, MPI_Comm comm);
    /// Closes if still open (collective), ignoring errors: call close().
    ~Hdf5File();
    Hdf5File(const Hdf5File &) = delete;
    Hdf5File &
    operator=(const Hdf5File &) = delete;

    /// Closes the file; returns agreed_error().
    std::string
    close();

    /// This rank's first error ("" if none; not collective).
    const std::string &
    error() const
    {
      return first_error;
    }
    /// The first error of the lowest rank that has one, on every rank.
    std::string
    agreed_error();
    /// Records an error of the caller's (e.g. a value out of range).
    void
    fail(const std::string &what);

    // Scalar attributes of the root group. Reading a missing attribute or
    // one of another type records an error and returns 0.
    void
    write(const std::string &name, double value);
    void
    write(const std::string &name, std::uint64_t value);
    bool
    has_attribute(const std::string &name); // not an error if absent
    double
    read_double(const std::string &name);
    std::uint64_t
    read_uint64(const std::string &name);

    /// A string as a dataset of bytes (no size limit, unlike attributes).
    void
    write(const std::string &name, const std::string &text);
    std::string
    read_string(const std::string &name);

    /// A table of `width` columns: this rank's rows (row-major), the ranks'
    /// rows one after the other. Intermediate groups ("a/b") are created.
    void
    write_rows(const std::string         &name,
               const std::vector<double> &rows,
               unsigned int               width);
    void
    write_rows(const std::string                &name,
               const std::vector<std::uint64_t> &rows,
               unsigned int                      width);
    void
    write_rows(const std::string                &name,
               const std::vector<std::uint32_t> &rows,
               unsigned int                      width);
    /// The same as write_rows, but this rank's `n_rows` rows come from
    /// `fill(first, n, out)`, which puts its rows first..first + n - 1
    /// (row-major, n x width) into `out`, in blocks of at most `block_rows`
    /// rows: the extra memory is one block, whatever the table's size. Every
    /// rank makes as many collective writes as the rank with most blocks.
    void
    write_rows_in_blocks(
      const std::string                                                 &name,
      std::uint64_t                                                      n_rows,
      unsigned int                                                       width,
      const std::function<void(std::uint64_t, std::uint64_t, double *)> &fill,
      std::uint64_t block_rows);
    void
    write_rows_in_blocks(
      const std::string &name,
      std::uint64_t      n_rows,
      unsigned int       width,
      const std::function<void(std::uint64_t, std::uint64_t, std::uint64_t *)>
                   &fill,
      std::uint64_t block_rows);
    /// The same table on every rank, written once.
    void
    write_table(const std::string         &name,
                const std::vector<double> &rows,
                unsigned int               width);

    /// Rows and width of a table (0, 0 and an error if absent or not 1-
    /// or 2-dimensional). Not collective, nor are the reads below.
    std::pair<std::uint64_t, unsigned int>
    shape(const std::string &name);
    /// The whole table (row-major); an error if its width is not `width`.
    std::vector<double>
    read_table(const std::string &name, unsigned int width);
    std::vector<std::uint64_t>
    read_uint64_table(const std::string &name, unsigned int width = 1);

    /// Joins tables on a key: `key_table` holds one uint64 key per row,
    /// `tables` (all with as many rows) the values. For each of `wanted`
    /// (sorted, unique) the row with that key is copied into `out[j]`
    /// (wanted.size() x width of table j). Reads in blocks, whatever the
    /// file's size. A wanted key absent from the file is an error naming
    /// `what`, unless `found` is given: then it tells which were there.
    void
    read_rows_by_key(const std::string                &key_table,
                     const std::vector<std::uint64_t> &wanted,
                     const std::vector<std::string>   &tables,
                     std::vector<std::vector<double>> &out,
                     const std::string                &what,
                     std::vector<char>                *found = nullptr);

  private:
    template <typename T>
    void
    write_distributed(const std::string    &name,
                      const std::vector<T> &rows,
                      unsigned int          width,
                      bool                  replicated);
    template <typename T>
    void
    write_blocks(
      const std::string                                            &name,
      std::uint64_t                                                 n_rows,
      unsigned int                                                  width,
      const std::function<void(std::uint64_t, std::uint64_t, T *)> &fill,
      std::uint64_t                                                 block_rows);
    template <typename T>
    void
    read_block(const std::string &name,
               std::uint64_t      first_row,
               std::uint64_t      n_rows,
               unsigned int       width,
               std::vector<T>    &out);
    void
    check(std::int64_t status, const std::string &what);
    bool
    skip() const;

    std::string  path;
    MPI_Comm     comm;
    bool         reading;
    std::int64_t file = -1; // hid_t
    std::string  first_error;
  };
} // namespace clbc::io

#endif
