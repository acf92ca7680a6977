#include <clbc/solvers/static_solver_parameters.h>

namespace clbc::solvers
{
  using namespace dealii::Patterns;
  using dealii::ParameterHandler;

  void
  SolverParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Solver");
    prm.declare_entry(
      "Load steps",
      "1",
      Integer(1),
      "Equal increments of the prescribed displacement (>= 1).");
    prm.declare_entry(
      "Max Newton iterations",
      "25",
      Integer(1),
      "Newton iterations per load step before the step is cut back.");
    prm.declare_entry(
      "Residual tolerance",
      "1e-10",
      Double(0., 1.),
      "Newton converges when the norm of the out-of-balance force on the free "
      "degrees of freedom is below this fraction of the norm of the internal "
      "force (dimensionless).");
    prm.declare_entry(
      "Displacement tolerance",
      "1e-10",
      Double(0., 1.),
      "Newton also converges when its correction is below this fraction of "
      "the displacement (dimensionless). At strains of 1e-6 the residual "
      "stagnates near 1e-10 of the internal force (the displacement is carried "
      "in positions X + u to 1e-16 |X|); this criterion ends the iteration there.");
    prm.declare_entry(
      "Stagnation tolerance",
      "1e-6",
      Double(0., 1.),
      "Newton also converges when the residual ratio is below this value and "
      "fell by less than half in the last iteration: the round-off floor of an "
      "ill-conditioned tangent (dimensionless; 0 disables).");
    prm.declare_entry(
      "Max cut-backs",
      "6",
      Integer(0, 30),
      "Times a load step that does not converge is halved before giving up.");
    prm.declare_entry(
      "Max line search steps",
      "8",
      Integer(0, 30),
      "Backtracking halvings of a Newton step that does not reduce the "
      "out-of-balance force.");
    prm.declare_entry(
      "Linear solver",
      "auto",
      Selection("auto|cg-amg|direct"),
      "'cg-amg': conjugate gradients with ML algebraic multigrid given the six "
      "rigid-body modes; 'direct': Amesos KLU; 'auto': direct up to "
      "'Direct solver max DoFs', else cg-amg.");
    prm.declare_entry(
      "Linear tolerance",
      "1e-10",
      Double(0., 1.),
      "CG stops at this fraction of the initial linear residual.");
    prm.declare_entry("Max linear iterations",
                      "5000",
                      Integer(1),
                      "CG iteration limit.");
    prm.declare_entry(
      "Direct solver max DoFs",
      "3000",
      Integer(0),
      "Largest number of degrees of freedom 'auto' solves directly.");
    prm.leave_subsection();
  }

  void
  SolverParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Solver");
    load_steps             = prm.get_integer("Load steps");
    max_newton_iterations  = prm.get_integer("Max Newton iterations");
    residual_tolerance     = prm.get_double("Residual tolerance");
    displacement_tolerance = prm.get_double("Displacement tolerance");
    stagnation_tolerance   = prm.get_double("Stagnation tolerance");
    max_cutbacks           = prm.get_integer("Max cut-backs");
    max_line_search_steps  = prm.get_integer("Max line search steps");
    linear_solver          = prm.get("Linear solver");
    linear_tolerance       = prm.get_double("Linear tolerance");
    max_linear_iterations  = prm.get_integer("Max linear iterations");
    direct_solver_max_dofs = prm.get_integer("Direct solver max DoFs");
    prm.leave_subsection();
  }
} // namespace clbc::solvers
