// Adds the wall time of its scope to a running total (s): the solvers'
// per-part timings in summary.json.
#ifndef clbc_solvers_scoped_timer_h
#define clbc_solvers_scoped_timer_h

#include <chrono>

namespace clbc::solvers
{
  struct ScopedTimer
  {
    double                               &total;
    std::chrono::steady_clock::time_point start =
      std::chrono::steady_clock::now();
    ~ScopedTimer()
    {
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                             start)
                 .count();
    }
  };
} // namespace clbc::solvers

#endif
