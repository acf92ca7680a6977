// A time series of parallel VTU files for ParaView: per step one piece per
// rank (<directory>/vtu/<name>_<step>.<rank>.vtu), a PVTU record naming
// them, and <directory>/<name>.pvd listing every step, all written whole
// (temp + rename), the record only once every piece exists.
#ifndef clbc_io_vtu_series_h
#define clbc_io_vtu_series_h

#include <mpi.h>

#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace clbc::io
{
  class VtuSeries
  {
  public:
    VtuSeries(const std::string &directory, const std::string &name, MPI_Comm comm);

    /// Writes step `step` at time `time` (collective): this rank's piece
    /// through `write_piece`, then on rank 0 the record through
    /// `write_record(stream, piece file names)` and the .pvd.
    void
    write(unsigned int                                    step,
          double                                          time,
          const std::function<void(std::ostream &)>      &write_piece,
          const std::function<void(std::ostream &, const std::vector<std::string> &)>
            &write_record);

    /// The steps listed in the .pvd so far (rank 0; empty elsewhere): time
    /// and record file, for checkpoints.
    using Records = std::vector<std::pair<double, std::string>>;
    const Records &
    records() const
    {
      return series;
    }
    /// Replaces them (the .pvd is rewritten at the next step).
    void
    set_records(const Records &r)
    {
      series = r;
    }

  private:
    std::string                                 directory, name;
    MPI_Comm                                    comm;
    std::vector<std::pair<double, std::string>> series;
  };
} // namespace clbc::io

#endif
