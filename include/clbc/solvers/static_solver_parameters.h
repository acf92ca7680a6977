// The "Solver" subsection: Newton, load stepping and the linear solver of the
// static problems.
#ifndef clbc_solvers_static_solver_parameters_h
#define clbc_solvers_static_solver_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace clbc::solvers
{
  struct SolverParameters
  {
    unsigned int load_steps;
    unsigned int max_newton_iterations;
    double       residual_tolerance;
    double       displacement_tolerance;
    double       stagnation_tolerance;
    unsigned int max_cutbacks;
    unsigned int max_line_search_steps;
    std::string  linear_solver; // auto, cg-amg, direct
    double       linear_tolerance;
    unsigned int max_linear_iterations;
    unsigned int direct_solver_max_dofs;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace clbc::solvers

#endif
