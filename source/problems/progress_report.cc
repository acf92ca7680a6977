#include <clbc/problems/observer_helpers.h>
#include <clbc/problems/run_observers.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>

namespace clbc::problems
{
  using namespace dealii;
  using namespace internal;

  ProgressReport::ProgressReport(dealii::ConditionalOStream   &log,
                                 const fracture::CrackTracker &tracker,
                                 const double                  interval,
                                 const double                  n_cells,
                                 const double                  end_time,
                                 const solvers::StabilityWatch &watch,
                                 const MPI_Comm                comm)
    : log(log)
    , tracker(tracker)
    , watch(watch)
    , interval(interval)
    , n_cells(n_cells)
    , t_end(end_time)
    , comm(comm)
    , last_clock(Clock::now())
    , last_step(0)
    , last_t(0.)
  {}

  std::string
  ProgressReport::observe(const StepState &s)
  {
    printed_now = false;
    if (!s.loop)
      return "";
    const unsigned int step = s.solver.step_number();
    const double       t    = s.solver.time();
    // Progress lines write the CSVs (collectively): the wall clock of rank
    // 0 decides for all, or ranks would part ways.
    const double since = seconds_since(last_clock);
    bool         due   = s.last;
    if (s.series && !s.last)
      due = Utilities::MPI::broadcast(comm, since >= interval, 0);
    if (!due)
      return "";
    const double rate     = (step - last_step) / std::max(since, 1e-9);
    const double sim_rate = (t - last_t) / std::max(since, 1e-9);
    const double eta      = (t_end - t) / std::max(sim_rate, 1e-300);
    const double dt       = watch.time_step();
    char         note[64] = "";
    if (dt < watch.state().dt_nominal)
      std::snprintf(note, sizeof(note), "  (dt %.3g s)", dt);
    log << "  " << std::setw(7) << step << "  " << std::scientific
        << std::setprecision(4) << t << std::defaultfloat << "  "
        << std::setw(9) << std::setprecision(4) << rate << "  "
        << std::setw(12) << std::setprecision(4) << rate * n_cells << "   "
        << std::setw(14) << std::setprecision(4) << tracker.area() << "   "
        << std::setprecision(3) << eta << " s" << note << std::endl;
    printed_now = true;
    last_clock  = Clock::now();
    last_step   = step;
    last_t      = t;
    return "";
  }

  void
  ProgressReport::start(const unsigned int step, const double t)
  {
    last_clock = Clock::now();
    last_step  = step;
    last_t     = t;
  }
} // namespace clbc::problems
