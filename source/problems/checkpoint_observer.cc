#include <clbc/problems/observer_helpers.h>
#include <clbc/problems/run_observers.h>

#include <deal.II/base/mpi.h>

#include <cstdio>
#include <unistd.h>

namespace clbc::problems
{
  using namespace dealii;
  using namespace internal;

  CheckpointObserver::CheckpointObserver(
    const DynamicCheckpoint          &checkpoint,
    const io::CheckpointParameters   &prm,
    const std::string                &directory,
    const unsigned int                verbosity,
    dealii::ConditionalOStream       &log,
    const solvers::StabilityWatch    &watch,
    const double                      stable_dt_initial,
    const unsigned int               &last_series_step,
    const std::vector<RunObserver *> &observers,
    const MPI_Comm                    comm)
    : checkpoint(checkpoint)
    , prm(prm)
    , directory(directory)
    , verbosity(verbosity)
    , log(log)
    , watch(watch)
    , stable_dt_initial(stable_dt_initial)
    , last_series_step(last_series_step)
    , observers(observers)
    , comm(comm)
    , last_clock(Clock::now())
  {
    log << "  SIGTERM, SIGINT or SIGUSR1 to a clbc process (rank 0: pid "
        << ::getpid()
        << "), or SIGUSR1 to mpirun, writes a checkpoint at the next step and "
           "stops (repeats are ignored)"
        << std::endl;
  }

  void
  CheckpointObserver::write(const solvers::ExplicitSolver &solver)
  {
    const auto     t0 = Clock::now();
    CheckpointData d;
    d.solver               = solver.state();
    d.run.watch            = watch.state();
    d.run.stable_dt_initial = stable_dt_initial;
    d.run.last_series_step = last_series_step;
    d.watch                = solver.watch_arrays();
    for (const RunObserver *o : observers)
      if (o != this)
        o->save(d);
    last_file = checkpoint.write(d, directory, prm.keep);
    ++n_written;
    last_clock = Clock::now();
    seconds += seconds_since(t0);
    if (verbosity >= 2 || io::StopSignals::received() != 0)
      log << "  step " << solver.step_number() << ": checkpoint " << last_file
          << " (" << seconds_since(t0) << " s)" << std::endl;
  }

  std::string
  CheckpointObserver::observe(const StepState &s)
  {
    if (!s.loop)
      return "";
    const unsigned int step = s.solver.step_number();
    const bool         root = Utilities::MPI::this_mpi_process(comm) == 0;
    int                due[3] = {prm.every_steps > 0 && step % prm.every_steps == 0,
                  root && prm.every_wall_seconds > 0. &&
                    seconds_since(last_clock) >= prm.every_wall_seconds,
                  io::StopSignals::received()};
    MPI_Allreduce(MPI_IN_PLACE, due, 3, MPI_INT, MPI_MAX, comm);
    // (a signal at the last step: the run is complete anyway)
    if (due[0] || ((due[1] || due[2]) && !s.last))
      write(s.solver);
    if (!due[2] || s.last)
      return "";
    stop_signal = due[2];
    char t[32];
    std::snprintf(t, sizeof(t), "%.6e", s.solver.time());
    return std::string("stopped by ") + io::StopSignals::name(stop_signal) +
           " at step " + std::to_string(step) + ", t = " + t +
           " s; the state is in " + last_file +
           ": continue with clbc --restart " + last_file + " and the same input";
  }

  void
  CheckpointObserver::finish(const solvers::ExplicitSolver &, io::Json &results)
  {
    results["interrupted"]         = stop_signal != 0;
    results["checkpoints_written"] = n_written;
    results["last_checkpoint"] =
      last_file.empty() ? io::Json(nullptr) : io::Json(last_file);
  }
} // namespace clbc::problems
