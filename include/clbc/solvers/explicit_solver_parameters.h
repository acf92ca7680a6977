// The "Time" subsection: the explicit central-difference integration.
#ifndef clbc_solvers_explicit_solver_parameters_h
#define clbc_solvers_explicit_solver_parameters_h

#include <deal.II/base/parameter_handler.h>

namespace clbc::solvers
{
  struct TimeParameters
  {
    double       end_time;          // s
    double       time_step;         // s
    double       safety_factor;     // dt <= factor x the stable estimate
    unsigned int check_interval;    // steps between stable-step checks
    bool         allow_unstable;    // run a user dt above the estimate
    bool         limit_to_stable;   // reduce a user dt above the estimate
    bool         adapt;             // reduce dt during the run instead of stopping
    double       max_energy_growth; // stop when K + U - W_ext exceeds this x max(W_ext, K0 + U0)

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace clbc::solvers

#endif
