// Helpers shared by the observers of a dynamic run (run_observers.h).
#ifndef clbc_problems_observer_helpers_h
#define clbc_problems_observer_helpers_h

#include <clbc/io/csv_series.h>
#include <clbc/problems/checkpoint.h>

#include <chrono>
#include <string>

namespace clbc::problems
{
  namespace internal
  {
    using Clock = std::chrono::steady_clock;

    inline double
    seconds_since(const Clock::time_point t0)
    {
      return std::chrono::duration<double>(Clock::now() - t0).count();
    }

    /// Series k of a checkpoint back into `csv`, its columns checked.
    inline void
    restore_series(const CheckpointData &d,
                   const unsigned int    k,
                   io::CsvSeries        &csv)
    {
      const std::string &file = d.path;
      if (d.series.size() != 3)
        throw CheckpointError("checkpoint '" + file + "' holds " +
                              std::to_string(d.series.size()) +
                              " CSV series, expected 3");
      if (d.series[k].columns != csv.column_names())
        throw CheckpointError("checkpoint '" + file +
                              "': its CSV series " + std::to_string(k) +
                              " has other columns");
      csv.set_rows(d.series[k].rows);
    }

    inline void
    save_series(CheckpointData &d, const unsigned int k, const io::CsvSeries &csv)
    {
      if (d.series.size() < 3)
        d.series.resize(3);
      d.series[k] = {csv.column_names(), csv.all_rows()};
    }
  } // namespace internal
} // namespace clbc::problems

#endif
