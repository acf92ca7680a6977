// The stable-step watch of the explicit run: decides after every step
// whether the step is kept, or undone and taken again with a shorter time
// step, or the run stops. No step whose state the stiffness bound (model::
// cell_stiffness_bound) finds unstable for its time step is kept.
//
// Every step: the edge pass tests each bond against its window of rt = L /
// l0 (ExplicitSolver::arm_watch), at the cost of one load, two subtractions
// and two minima per bond, the margin folded into the step's one collective.
// A cell's window is set at its last check: its six rt then +- ln(h) / S,
// where h = (2 / dt)^2 / omega_c^2 is the headroom its bound left (ln(h) at
// most model::window_log_headroom_cap) and S the potential's sensitivity
// (model::compression_sensitivity: how fast ln of the bound changes with a
// bond's rt); a bond the bound cannot see (model::detached_bonds) has the
// window [cut-off, any finite length]; a bond's window is the intersection
// of its cells'. While its bonds stay inside, no cell's bound can have grown
// by more than h since its check (theory.md §8).
// When a bond leaves its window, the cells that left theirs get the full
// bound (every 'Stability check interval' steps all cells, a backstop); if it
// finds the step unstable, the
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
  /// The watch's state that a checkpoint keeps (the windows are the
  /// solver's: ExplicitSolver::watch_arrays()).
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
    /// Full checks of a reduced step left out: the step's trip had bounded
    /// a cell that ruled its growth out.
    unsigned int n_growth_checks_skipped = 0;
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
    /// the initial bound), arming the per-step test from the cell bounds of
    /// the solver's last stable_time_step(); or a restart with `restored`
    /// (the solver's windows restored too, or, `armed` false, set from its
    /// state).
    void
    start(ExplicitSolver &solver, double dt);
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
