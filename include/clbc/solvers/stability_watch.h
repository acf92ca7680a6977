// The stable-step watch of the explicit run: decides after every step
// whether the step is kept, or undone and taken again with a shorter time
// step, or the run stops. No step whose state the stiffness bound (model::
// cell_stiffness_bound) finds unstable for its time step is kept.
//
// Every step: the edge pass checks each bond against a trip length (see
// lattice::Lattice::arm_compression_watch), at the cost of one load, one
// subtraction and one minimum per bond, the margin folded into the step's one
// collective. The trip lengths are set at each full check: a bond trips once
// it is shorter than min(its length then, its reference length) by delta =
// ln(h) / S, where h = (dt_bound / dt)^2 >= 1 is the headroom the full bound
// left (omega^2 may grow by h before dt is unstable) and S the potential's
// compression sensitivity (model::compression_sensitivity: how fast ln of the
// bound grows as a bond shortens). Until a bond trips, no cell's bound can
// have grown by more than h since the check; a bond back at or beyond its
// reference length is covered by the initial state's bound.
// When a bond trips (or every 'Stability check interval' steps, a backstop)
// the full bound runs on the new state; if it finds the step unstable, the
// solver returns to the state before it (ExplicitSolver::keep_state() /
// roll_back()) and the step is taken again with 'Safety factor' x the bound
// of the state that failed (a stiffer state than the one returned to). The
// time step grows back at the periodic checks only, so that a restart from a
// checkpoint takes the same steps.
#ifndef clbc_solvers_stability_watch_h
#define clbc_solvers_stability_watch_h

#include <clbc/solvers/explicit_solver.h>
#include <clbc/solvers/explicit_solver_parameters.h>

#include <deal.II/base/conditional_ostream.h>

#include <string>

namespace clbc::solvers
{
  /// The watch's state that a checkpoint keeps (its trip lengths are set
  /// again from the restored state: rearm()).
  struct WatchState
  {
    double       dt = 0., dt_nominal = 0., min_dt = 0.;
    unsigned int n_reductions = 0;
    bool         warned_dt    = false;
    /// Counters for summary.json: full bounds over all cells, steps whose
    /// per-step test tripped, steps undone and taken again, and unstable
    /// states the periodic backstop found without a trip (the per-step test
    /// missed them: S too small).
    unsigned int n_full_checks = 0, n_trips = 0, n_rollbacks = 0,
                 n_backstop_finds = 0;
  };

  /// What the watch says of the last step.
  enum class StepVerdict
  {
    keep,  ///< stable: observe it, go on
    retry, ///< unstable: the state before it is back, take it again
    stop   ///< unstable and the step cannot shrink (stop_reason())
  };

  class StabilityWatch
  {
  public:
    /// With the run's time parameters and S (1 per unit rt) of its
    /// potentials, the largest of model::compression_sensitivity().
    StabilityWatch(const TimeParameters      &time,
                   double                     sensitivity,
                   unsigned int               verbosity,
                   dealii::ConditionalOStream &log);

    /// A run from t = 0 with the time step dt (the user's, checked against
    /// the initial bound `initial`), arming the per-step test at the solver's
    /// state; or a restart with `restored` (the solver's windows restored
    /// too, or, `armed` false, set from its state).
    void
    start(ExplicitSolver &solver, const StableStep &initial, double dt);
    void
    start(ExplicitSolver &solver, const WatchState &restored, bool armed);

    /// The time step for the next step (s).
    double
    time_step() const
    {
      return s.dt;
    }
    const WatchState &
    state() const
    {
      return s;
    }

    /// After solver.step() from a state saved with solver.keep_state():
    /// keep, or roll the solver back (retry: take the step again with
    /// time_step(); stop: the last kept state is back).
    StepVerdict
    check(ExplicitSolver &solver);

    /// Sets the windows from the current state (a full bound, no decision).
    void
    rearm(ExplicitSolver &solver);

    const std::string &
    stop_reason() const
    {
      return reason;
    }

  private:
    void
    arm(ExplicitSolver &solver);

    const TimeParameters       &tp;
    const double                sensitivity;
    const unsigned int          verbosity;
    dealii::ConditionalOStream &log;
    WatchState                  s;
    std::string                 reason;
  };
} // namespace clbc::solvers

#endif
