// A time series of parallel VTU files for ParaView: per step one piece per
// rank (<directory>/vtu/<name>_<step>.<rank>.vtu), a PVTU record naming
// them, and <directory>/<name>.pvd listing every step, all written whole
// (temp + rename), the record only once every piece exists.
//
// In the background mode each rank writes its piece on a second thread
// while the caller goes on; the record and the .pvd follow at the next
// write() or at finish(), on the calling thread (they are collective).
#ifndef clbc_io_vtu_series_h
#define clbc_io_vtu_series_h

#include <functional>
#include <future>
#include <memory>
#include <mpi.h>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace clbc::io
{
  class VtuSeries
  {
  public:
    using PieceWriter = std::function<void(std::ostream &)>;
    using RecordWriter =
      std::function<void(std::ostream &, const std::vector<std::string> &)>;

    VtuSeries(const std::string &directory,
              const std::string &name,
              MPI_Comm           comm,
              bool               background = false);

    /// Waits for a piece still being written (no record: a failed or
    /// abandoned run keeps the series of its complete steps).
    ~VtuSeries();

    /// Writes step `step` at time `time` (collective): this rank's piece
    /// through `write_piece`, then on rank 0 the record through
    /// `write_record(stream, piece file names)` and the .pvd. In the
    /// background mode both writers must own what they write (they run
    /// after this call returns) and `write_piece` runs on another thread.
    void
    write(unsigned int        step,
          double              time,
          const PieceWriter  &write_piece,
          const RecordWriter &write_record);

    /// Completes the step in flight (collective; a no-op without one):
    /// call after the last write() in the background mode. Throws on every
    /// rank if any rank's piece or the record failed.
    void
    finish();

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
    struct Pending
    {
      std::string       base; // <name>_<step>
      double            time;
      RecordWriter      write_record;
      std::future<void> piece;
    };

    std::string                                 directory, name;
    MPI_Comm                                    comm;
    bool                                        background;
    std::vector<std::pair<double, std::string>> series;
    std::unique_ptr<Pending>                    pending;
  };
} // namespace clbc::io

#endif
