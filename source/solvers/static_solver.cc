#include <clbc/solvers/scoped_timer.h>
#include <clbc/solvers/static_solver.h>

#include <deal.II/base/mpi.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

#include <ml_MultiLevelPreconditioner.h>

#include <chrono>
#include <cmath>
#include <iomanip>

namespace clbc::solvers
{
  using namespace dealii;

  StaticSolver::StaticSolver(lattice::Lattice           &lattice,
                             const SolverParameters     &prm,
                             const DirichletDofs        &dirichlet,
                             const ConditionalOStream   &log,
                             const unsigned int          verbosity)
    : lat(lattice)
    , prm(prm)
    , dirichlet(dirichlet)
    , log(log)
    , verbosity(verbosity)
  {
    const auto n_dofs = lat.layout().dof_handler().n_dofs();
    use_direct =
      prm.linear_solver == "direct" ||
      (prm.linear_solver == "auto" && n_dofs <= prm.direct_solver_max_dofs);
    ghosted = lat.layout().make_ghosted_vector();
    g       = lat.layout().make_vector();
    rhs     = lat.layout().make_vector();
    du      = lat.layout().make_vector();
    make_constraints(0., ghosted, constraints);
    lattice::reinit_matrix(lat.layout(), constraints, K);
    if (!use_direct)
      rigid_modes = lattice::rigid_body_modes(lat.layout());
  }


  double
  StaticSolver::make_constraints(const double               load_value,
                                 const Vector              &u,
                                 AffineConstraints<double> &c) const
  {
    c.clear();
    c.reinit(lat.layout().locally_relevant_dofs());
    double max_inh = 0.;
    auto   add     = [&](global_dof_index d, double target) {
      if (c.is_constrained(d))
        return;
      c.add_line(d);
      const double inh = target - u(d);
      c.set_inhomogeneity(d, inh);
      max_inh = std::max(max_inh, std::abs(inh));
    };
    // a DoF both fixed and loaded is fixed
    for (const auto d : dirichlet.fixed)
      add(d, 0.);
    for (const auto d : dirichlet.loaded)
      add(d, load_value);
    c.close();
    return Utilities::MPI::max(max_inh, lat.layout().communicator());
  }

  double
  StaticSolver::free_residual(const Vector &u, double &internal_force_norm)
  {
    {
      ScopedTimer t{time.residual};
      lat.gradient(u, g);
      ++time.n_residuals;
    }
    internal_force_norm = g.l2_norm();
    constraints.set_zero(g);
    return g.l2_norm();
  }

  unsigned int
  StaticSolver::solve_linear(Vector &x, const Vector &b)
  {
    ScopedTimer timer{time.linear};
    x = 0.;
    if (use_direct)
      {
        SolverControl                                  control(1, 0.);
        TrilinosWrappers::SolverDirect::AdditionalData data(false,
                                                            "Amesos_Klu");
        TrilinosWrappers::SolverDirect                 solver(control, data);
        solver.solve(K, x, b);
        return 1;
      }
    // The multigrid hierarchy is built once per load step and reused by its
    // later Newton iterations: their tangents differ little, and the ML
    // set-up costs more than the CG iterations it saves.
    if (!amg)
      {
        Teuchos::ParameterList ml;
        ML_Epetra::SetDefaults("SA", ml);
        ml.set("ML output", verbosity >= 3 ? 10 : 0);
        ml.set("max levels", 10);
        ml.set("aggregation: type", "Uncoupled");
        ml.set("aggregation: threshold", 0.);
        ml.set("smoother: type", "Chebyshev");
        ml.set("smoother: sweeps", 2);
        ml.set("coarse: type", "Amesos-KLU");
        ml.set("coarse: max size", 2000);
        ml.set("null space: type", "pre-computed");
        ml.set("null space: dimension", 6);
        ml.set("null space: vectors", rigid_modes.data());
        amg = std::make_unique<TrilinosWrappers::PreconditionAMG>();
        amg->initialize(K, ml);
      }
    SolverControl    control(prm.max_linear_iterations,
                          prm.linear_tolerance * b.l2_norm());
    SolverCG<Vector> cg(control);
    cg.solve(K, x, b, *amg);
    if (verbosity >= 3)
      log << "        CG: " << control.last_step() << " iterations"
          << std::endl;
    return control.last_step();
  }

  bool
  StaticSolver::equilibrate(const double    load_value,
                            Vector         &u,
                            StepStatistics &stats)
  {
    history.clear();
    amg.reset();
    const Vector u_start = u;
    for (unsigned int it = 0; it <= prm.max_newton_iterations; ++it)
      {
        ghosted = u;
        const double max_inh =
          make_constraints(load_value, ghosted, constraints);
        double       fnorm = 0.;
        const double rnorm = free_residual(ghosted, fnorm);
        const double ratio = fnorm > 0. ? rnorm / fnorm : 0.;
        history.push_back(ratio);
        if (verbosity >= 2)
          log << "      Newton " << std::setw(2) << it
              << ": |R_free|/|f_int| = " << std::scientific
              << std::setprecision(3) << ratio << "  boundary gap " << max_inh
              << std::defaultfloat << std::endl;
        if (!std::isfinite(rnorm))
          break;
        // Round-off floor of an ill-conditioned tangent (e.g. nu > 1/4 on a
        // coarse mesh, where the negative angle terms nearly cancel the pair
        // terms): the residual has stopped falling at an already small value.
        const bool stagnated = it >= 2 && ratio <= prm.stagnation_tolerance &&
                               ratio > 0.5 * history[history.size() - 2];
        if (max_inh == 0. && (ratio <= prm.residual_tolerance || stagnated))
          {
            stats.newton_iterations = it;
            current_load            = load_value;
            return true;
          }
        if (it == prm.max_newton_iterations)
          break;

        {
          ScopedTimer t{time.assembly};
          lattice::assemble(lat, ghosted, constraints, K, rhs);
          ++time.n_assemblies;
        }
        try
          {
            stats.linear_iterations += solve_linear(du, rhs);
          }
        catch (const std::exception &e)
          {
            if (verbosity >= 2)
              log << "      linear solver failed: " << e.what() << std::endl;
            break;
          }
        constraints.distribute(du);
        // The round-off floor: positions X + u carry u to about 1e-16 |X|, so
        // at small strains the residual stagnates; a correction this small
        // relative to u ends the iteration.
        if (max_inh == 0.)
          {
            const double unorm    = u.l2_norm();
            const double ratio_du = unorm > 0. ? du.l2_norm() / unorm : 0.;
            if (verbosity >= 2)
              log << "               |du|/|u| = " << std::scientific
                  << std::setprecision(3) << ratio_du << std::defaultfloat
                  << std::endl;
            if (ratio_du <= prm.displacement_tolerance)
              {
                u.add(1., du);
                stats.newton_iterations = it + 1;
                current_load            = load_value;
                return true;
              }
          }

        // Backtracking on the out-of-balance force; the step that closes the
        // boundary gap is taken whole.
        double alpha    = 1.;
        bool   accepted = false;
        Vector trial    = u;
        for (unsigned int ls = 0; ls <= prm.max_line_search_steps;
             ++ls, alpha *= 0.5)
          {
            trial = u;
            trial.add(alpha, du);
            if (max_inh > 0.)
              {
                accepted = true;
                break;
              }
            ghosted         = trial;
            double       fn = 0.;
            const double rn = free_residual(ghosted, fn);
            if (std::isfinite(rn) && rn < (1. - 1e-4 * alpha) * rnorm)
              {
                accepted = true;
                break;
              }
          }
        if (!accepted)
          break;
        u = trial;
      }
    u = u_start;
    return false;
  }

  bool
  StaticSolver::follow_load_path(
    const double                                       final_value,
    const unsigned int                                 n_steps,
    Vector                                            &u,
    const std::function<bool(double, const Vector &)> &on_step,
    PathStatistics                                    &stats)
  {
    const double start    = current_load;
    const double nominal  = (final_value - start) / n_steps;
    double       step     = nominal;
    unsigned int halvings = 0;
    while (std::abs(final_value - current_load) >
           1e-12 * std::abs(final_value - start))
      {
        double target = current_load + step;
        if ((final_value - target) * (final_value - start) < 0.)
          target = final_value;
        StepStatistics s;
        if (equilibrate(target, u, s))
          {
            ++stats.steps;
            stats.newton_iterations += s.newton_iterations;
            stats.linear_iterations += s.linear_iterations;
            if (verbosity >= 1)
              log << "    load " << std::setprecision(6) << target
                  << " m: " << s.newton_iterations << " Newton, "
                  << s.linear_iterations << " linear iterations" << std::endl;
            if (!on_step(target, u))
              return true;
            // grow back toward the nominal step after a successful cut-back
            if (halvings > 0)
              {
                step *= 2.;
                --halvings;
              }
            continue;
          }
        if (halvings == prm.max_cutbacks)
          {
            log << "    load step to " << target << " m failed after "
                << halvings << " cut-backs" << std::endl;
            return false;
          }
        step *= 0.5;
        ++halvings;
        ++stats.cutbacks;
        if (verbosity >= 1)
          log << "    cut back: step " << step << " m" << std::endl;
      }
    return true;
  }

  double
  StaticSolver::strain_energy(const Vector &u)
  {
    ghosted = u;
    return lat.gradient(ghosted, g, true);
  }

  double
  StaticSolver::reaction(const Vector &u)
  {
    ghosted = u;
    lat.gradient(ghosted, g);
    double sum = 0.;
    for (const auto d : dirichlet.loaded)
      if (lat.layout().locally_owned_dofs().is_element(d))
        sum += g(d);
    return Utilities::MPI::sum(sum, lat.layout().communicator());
  }
} // namespace clbc::solvers
