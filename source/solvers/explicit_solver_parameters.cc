#include <clbc/io/parameter_parsing.h>
#include <clbc/solvers/explicit_solver_parameters.h>

namespace clbc::solvers
{
  using namespace dealii::Patterns;
  using dealii::ParameterHandler;

  void
  TimeParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Time");
    prm.declare_entry("End time",
                      "1e-5",
                      Double(),
                      "Dynamic problems: simulated time to reach (s), > 0; "
                      "the run starts at t = 0.");
    prm.declare_entry(
      "Time step",
      "5e-8",
      Double(),
      "Dynamic problems: time step of the central-difference integration "
      "(s), > 0. Refused at the start if above 'Safety factor' times the "
      "stable estimate of the initial state (unless 'Limit to stable "
      "estimate', which takes that smaller step, or 'Allow unstable time "
      "step'); 0 picks that step.");
    prm.declare_entry(
      "Safety factor",
      "0.9",
      Double(0., 1.),
      "Largest allowed time step as a fraction of the stable estimate "
      "2 / omega_max, omega_max bounded cell by cell from the bonds' current "
      "stiffness (dimensionless, 0 to 1).");
    prm.declare_entry(
      "Stability check interval",
      "200",
      Integer(1),
      "Time steps between full checks of the stable time step over every "
      "cell, the backstop of the stability watch, which tests every bond at "
      "every step against the window of lengths within which its cells "
      "cannot outgrow the step and checks the cells that left it (bonds "
      "stiffen steeply in compression). A step found unstable is undone and "
      "taken again with a shorter step ('Adapt time step') or the run stops "
      "at the last stable state, naming step, time and cell. The step grows "
      "back at full checks only: while it is below the nominal step they "
      "come 10 times as often (every interval / 10 steps; every step for "
      "an interval below 20), but for those at which a cell the step's trip "
      "checked already rules the growth out. A "
      "full check costs about 5 force evaluations: 2.5 % of the stepping at "
      "200 (doc/theory.md §8).");
    prm.declare_entry(
      "Limit to stable estimate",
      "false",
      Bool(),
      "Instead of refusing a 'Time step' above 'Safety factor' times the "
      "stable estimate of the initial state, use that smaller step (e.g. the "
      "paper's 0.05 us, or less where the mesh needs it).");
    prm.declare_entry(
      "Adapt time step",
      "true",
      Bool(),
      "When the stability watch finds the stable estimate fallen below the "
      "time step (bonds stiffen in compression, e.g. at a closing crack or "
      "colliding fragments), undo that step and take it again with 'Safety "
      "factor' times the estimate, letting the step grow back toward 'Time "
      "step' when the estimate recovers; false: report and stop at the last "
      "stable state. Either way no step beyond the estimate is kept.");
    prm.declare_entry(
      "Allow unstable time step",
      "false",
      Bool(),
      "Run with a 'Time step' above the stable estimate (the watch is off, "
      "the periodic checks only report); for experiments.");
    prm.declare_entry(
      "Max energy growth",
      "0.05",
      Double(0.),
      "Stop when the energy balance residual K + U - K0 - U0 - W_ext exceeds "
      "this fraction of max(W_ext, K0 + U0) and is positive (energy created "
      "by an instability; dimensionless, 0 disables).");
    prm.leave_subsection();
  }

  void
  TimeParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Time");
    end_time          = prm.get_double("End time");
    time_step         = prm.get_double("Time step");
    safety_factor     = prm.get_double("Safety factor");
    check_interval    = prm.get_integer("Stability check interval");
    allow_unstable    = prm.get_bool("Allow unstable time step");
    limit_to_stable   = prm.get_bool("Limit to stable estimate");
    adapt             = prm.get_bool("Adapt time step");
    max_energy_growth = prm.get_double("Max energy growth");
    if (!(end_time > 0.) || !std::isfinite(end_time))
      io::reject("Time/End time",
                 prm.get("End time"),
                 "must be a finite time > 0 (s): the run starts at t = 0");
    if (!(time_step >= 0.) || !std::isfinite(time_step))
      io::reject("Time/Time step",
                 prm.get("Time step"),
                 "must be > 0 (s), or 0 for the stable estimate");
    if (time_step > end_time)
      io::reject("Time/Time step",
                 prm.get("Time step"),
                 "is longer than 'Time/End time' = " + prm.get("End time"));
    if (!(safety_factor > 0.))
      io::reject("Time/Safety factor", prm.get("Safety factor"), "must be > 0");
    prm.leave_subsection();
  }
} // namespace clbc::solvers
