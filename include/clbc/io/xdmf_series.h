// A time series of HDF5 files for ParaView: <directory>/<name>.xdmf (XDMF
// 2, a temporal collection of one <Grid> per step) naming heavy data in
// <directory>/hdf5/. The .xdmf is rewritten whole (temp + rename) after
// each step, so a run that stops leaves one listing every complete step.
#ifndef clbc_io_xdmf_series_h
#define clbc_io_xdmf_series_h

#include <mpi.h>
#include <string>
#include <vector>

namespace clbc::io
{
  class XdmfSeries
  {
  public:
    /// Creates <directory>/hdf5 (collective).
    XdmfSeries(const std::string &directory,
               const std::string &name,
               MPI_Comm           comm);

    /// "hdf5/<name>_<step>.h5": relative to `directory`, as the .xdmf
    /// names it.
    std::string
    h5_file(unsigned int step) const;

    /// The file's path on disk.
    std::string
    path(const std::string &h5_file) const;

    /// Appends one step: `grid` is its <Grid> element (with its <Time>),
    /// as rank 0 has it; rewrites the .xdmf (collective; throws on every
    /// rank if rank 0 fails).
    void
    add(const std::string &grid);

    /// The <Grid> elements listed so far (rank 0; empty elsewhere), for
    /// checkpoints.
    using Records = std::vector<std::string>;
    const Records &
    records() const
    {
      return grids;
    }
    /// Replaces them (the .xdmf is rewritten at the next step).
    void
    set_records(const Records &r)
    {
      grids = r;
    }

  private:
    std::string directory, name;
    MPI_Comm    comm;
    Records     grids;
  };

  /// Completes files written collectively to temporaries <path>.tmp
  /// (collective): if no rank reports an error (`local_error` empty), rank
  /// 0 renames each to <path>; otherwise, or if a rename fails, it removes
  /// the temporaries left and every rank throws the first error. Heavy data
  /// thus appears whole or not at all.
  void
  publish_on_root(MPI_Comm                        comm,
                  const std::vector<std::string> &paths,
                  const std::string              &local_error);
} // namespace clbc::io

#endif
