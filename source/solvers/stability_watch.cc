#include <clbc/solvers/stability_watch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace clbc::solvers
{
  namespace
  {
    std::string
    format(const char *f, const double v)
    {
      char buf[64];
      std::snprintf(buf, sizeof(buf), f, v);
      return buf;
    }

    std::string
    where(const StableStep &b)
    {
      std::ostringstream m;
      m << "set by the cell at (" << b.worst_cell[0] << ", " << b.worst_cell[1]
        << ", " << b.worst_cell[2] << ") m, material id " << b.worst_material;
      return m.str();
    }

    // A step the bound allows, rounded down to 3 significant digits: the
    // bound differs between partitions in its last bits (positions summed in
    // another order), a step of 3 digits does not, but for bounds within
    // 1e-16 of a rounding point.
    double
    round_down(const double dt)
    {
      if (!(dt > 0.) || !std::isfinite(dt))
        return dt;
      const double scale = std::pow(10., std::floor(std::log10(dt)) - 2.);
      return std::floor(dt / scale * (1. + 1e-14)) * scale;
    }
  } // namespace

  StabilityWatch::StabilityWatch(const TimeParameters       &time,
                                 const double                sensitivity,
                                 const unsigned int          verbosity,
                                 dealii::ConditionalOStream &log)
    : tp(time)
    , sensitivity(sensitivity)
    , verbosity(verbosity)
    , log(log)
  {}

  void
  StabilityWatch::start(ExplicitSolver &solver, const double dt)
  {
    s            = WatchState();
    s.dt         = dt;
    s.dt_nominal = dt;
    s.min_dt     = dt;
    arm(solver);
  }

  void
  StabilityWatch::start(ExplicitSolver   &solver,
                        const WatchState &restored,
                        const bool        armed)
  {
    s = restored;
    // the windows restored with the solver's arrays; the trips' windows
    // need S as arm() gives it
    solver.set_watch_sensitivity(sensitivity);
    if (!armed && !tp.allow_unstable)
      rearm(solver);
  }

  void
  StabilityWatch::rearm(ExplicitSolver &solver)
  {
    ++s.n_full_checks;
    solver.stable_time_step(false);
    arm(solver);
  }

  void
  StabilityWatch::arm(ExplicitSolver &solver)
  {
    // the cells' bounds may grow up to omega^2 = (2 / dt)^2
    solver.arm_watch(tp.allow_unstable ? -1. : 4. / (s.dt * s.dt), sensitivity);
  }

  StepVerdict
  StabilityWatch::check(ExplicitSolver &solver)
  {
    const double       margin   = solver.watch_margin();
    const unsigned int step     = solver.step_number();
    const bool         tripped  = !(margin >= 0.);
    // a reduced step checks 10 times as often, to grow back (every step
    // for an interval below 20)
    const unsigned int interval =
      s.dt < s.dt_nominal ? std::max(1u, tp.check_interval / 10) :
                            tp.check_interval;
    bool periodic = step % interval == 0;
    if (!tripped && !periodic)
      return StepVerdict::keep;
    const double dt_used = solver.time_step();
    // whether a stable estimate lets the step grow back (at a full check)
    const auto lets_grow = [&](const double estimate) {
      return tp.safety_factor * estimate > 1.5 * s.dt;
    };
    // The checks in between the backstop's (a reduced step) are there to let
    // the step grow back: not needed where a cell this step's trip bounded
    // rules the growth out (the step the trip allows is at least the one
    // of all cells), so the run takes the same steps without them.
    if (periodic && tripped && step % tp.check_interval != 0 &&
        !lets_grow(solver.recheck_watch().dt))
      {
        periodic = false;
        ++s.n_growth_checks_skipped;
      }
    // a trip: the cells of the edges that left their windows; the periodic
    // backstop: all cells
    StableStep b;
    if (periodic)
      {
        ++s.n_full_checks;
        b = solver.stable_time_step(false);
      }
    else
      b = solver.recheck_watch(); // reduced in the step's collective
    s.n_trips += tripped;
    const double t = solver.time();
    if (!(dt_used <= b.dt) && !tp.allow_unstable)
      {
        s.n_backstop_finds += !tripped;
        solver.roll_back();
        if (tp.adapt && b.dt > 1e-6 * s.dt_nominal)
          {
            // the windows from the state returned to, for the shorter step
            s.dt = std::min(round_down(tp.safety_factor * b.dt), dt_used);
            rearm(solver);
          }
        if (!tp.adapt || !(b.dt > 1e-6 * s.dt_nominal))
          {
            solver.locate(b); // (the cells' reference positions: any state)
            reason =
              "at step " + std::to_string(step) + ", t = " +
              format("%.6e", t) + " s, the stable time step fell to " +
              format("%.4e", b.dt) + " s (time step " + format("%.4e", dt_used) +
              " s), " + where(b) +
              " (bonds stiffen steeply in compression); the state of step " +
              std::to_string(solver.step_number()) +
              ", the last stable one, is kept" +
              (tp.adapt ? std::string(": the step would have to shrink "
                                      "a millionfold") :
                          std::string("; reduce 'Time/Time step' or "
                                      "set 'Time/Adapt time step'"));
            return StepVerdict::stop;
          }
        const double reduced = round_down(tp.safety_factor * b.dt);
        // (a condition the same on every rank: without a message, no
        // broadcast of where)
        if (s.n_reductions == 0 || verbosity >= 2)
          {
            solver.locate(b);
            log << "  step " << step << ", t = " << t
                << " s: the stable time step fell to " << b.dt << " s, "
                << where(b) << "; the step is taken again from step "
                << solver.step_number() << " with time step " << reduced << " s"
                << (s.n_reductions == 0 && verbosity < 2 ?
                      " (further changes: Output/Verbosity = 2)" :
                      "")
                << std::endl;
          }
        s.dt = std::min(reduced, dt_used);
        ++s.n_reductions;
        ++s.n_rollbacks;
        s.min_dt = std::min(s.min_dt, s.dt);
        return StepVerdict::retry;
      }
    // the step is kept; the time step grows back at periodic checks only
    if (periodic && s.dt < s.dt_nominal && lets_grow(b.dt))
      s.dt = std::min(s.dt_nominal, round_down(0.8 * tp.safety_factor * b.dt));
    else if (dt_used > 0.97 * b.dt && !s.warned_dt)
      {
        solver.locate(b);
        log << "  warning: at step " << step << ", t = " << t
            << " s, the time step " << dt_used
            << " s is within 3 % of the stable estimate " << b.dt << " s, "
            << where(b) << std::endl;
        s.warned_dt = true;
      }
    if (periodic)
      arm(solver);
    return StepVerdict::keep;
  }
} // namespace clbc::solvers
