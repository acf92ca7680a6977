// Static equilibrium of the lattice under prescribed displacements:
// Newton-Raphson on the exact tangent with a backtracking line search, load
// stepping with cut-back, CG + ML AMG (given the rigid-body modes) or a direct
// solver.
#ifndef clbc_solvers_static_solver_h
#define clbc_solvers_static_solver_h

#include <clbc/lattice/lattice.h>
#include <clbc/lattice/stiffness.h>
#include <clbc/solvers/static_solver_parameters.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/lac/trilinos_precondition.h>

#include <functional>
#include <memory>

namespace clbc::solvers
{
  using lattice::global_dof_index;
  using lattice::Matrix;
  using lattice::Vector;

  /// Dirichlet DoFs (locally relevant): held at zero, or at the load value.
  struct DirichletDofs
  {
    std::vector<global_dof_index> fixed;
    std::vector<global_dof_index> loaded;
  };

  struct StepStatistics
  {
    unsigned int newton_iterations = 0;
    unsigned int linear_iterations = 0;
  };

  struct PathStatistics
  {
    unsigned int steps             = 0;
    unsigned int cutbacks          = 0;
    unsigned int newton_iterations = 0;
    unsigned int linear_iterations = 0;
  };

  class StaticSolver
  {
  public:
    StaticSolver(lattice::Lattice                 &lattice,
                 const SolverParameters           &prm,
                 const DirichletDofs              &dirichlet,
                 const dealii::ConditionalOStream &log,
                 unsigned int                      verbosity);

    /// Equilibrium with the loaded DoFs at `load_value` (m), starting from u.
    /// On failure u is left unchanged and false is returned.
    bool
    equilibrate(double load_value, Vector &u, StepStatistics &stats);

    /// Follows the load from the current value of the loaded DoFs to
    /// `final_value` in `n_steps` steps, halving a step that fails (up to the
    /// cut-back limit). After each converged step `on_step(load_value, u)` is
    /// called; it returns false to stop. Returns false if the path could not
    /// be followed.
    bool
    follow_load_path(double       final_value,
                     unsigned int n_steps,
                     Vector      &u,
                     const std::function<bool(double, const Vector &)> &on_step,
                     PathStatistics                                    &stats);

    /// The strain energy W(u) - W(rest) of the lattice (J).
    double
    strain_energy(const Vector &u);

    /// Sum over the loaded DoFs of dW/du: the force the loading applies (N).
    double
    reaction(const Vector &u);

    /// Wall time (s, this rank) spent in stiffness assembly, linear solves
    /// (including the AMG set-up) and residual evaluations (force loop).
    struct Timings
    {
      double       assembly = 0., linear = 0., residual = 0.;
      unsigned int n_assemblies = 0, n_residuals = 0;
    };
    const Timings &
    timings() const
    {
      return time;
    }

    /// The residual history of the last equilibrate() (||R_free|| / ||f_int||).
    const std::vector<double> &
    residual_history() const
    {
      return history;
    }

  private:
    double
    make_constraints(double                             load_value,
                     const Vector                      &u_ghosted,
                     dealii::AffineConstraints<double> &c) const;
    double
    free_residual(const Vector &u, double &internal_force_norm);
    unsigned int
    solve_linear(Vector &du, const Vector &rhs);

    lattice::Lattice                 &lat;
    const SolverParameters           &prm;
    DirichletDofs                     dirichlet;
    const dealii::ConditionalOStream &log;
    unsigned int                      verbosity;
    bool                              use_direct;
    Matrix                            K;
    Vector                            ghosted, g, rhs, du;
    std::vector<double>               rigid_modes;
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionAMG> amg;
    dealii::AffineConstraints<double>                          constraints;
    std::vector<double>                                        history;
    double  current_load = 0.;
    Timings time;
  };
} // namespace clbc::solvers

#endif
