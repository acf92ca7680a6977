#include <clbc/io/field_output.h>
#include <clbc/io/files.h>
#include <clbc/model/box_lattice_strength.h>
#include <clbc/problems/uniaxial_test.h>
#include <clbc/solvers/static_solver.h>
#include <clbc/utilities/agreed_error.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <iterator>
#include <sstream>

namespace clbc::problems
{
  using namespace dealii;

  namespace
  {
    solvers::DirichletDofs
    dirichlet_dofs(const Simulation &sim)
    {
      const auto            &bc = sim.prm.boundary_conditions;
      solvers::DirichletDofs d;
      for (const auto &f : bc.fixed)
        for (const auto c : f.components)
          {
            const auto dofs =
              sim.boundary_dofs(f.boundary_id, c, "Boundary conditions/Fixed");
            d.fixed.insert(d.fixed.end(), dofs.begin(), dofs.end());
          }
      for (const auto &p : bc.pinned)
        {
          const auto dofs =
            sim.vertex_dofs(p.location,
                            p.components,
                            "Boundary conditions/Pinned points");
          d.fixed.insert(d.fixed.end(), dofs.begin(), dofs.end());
        }
      d.loaded = sim.boundary_dofs(bc.loaded_boundary,
                                   bc.loaded_component,
                                   "Boundary conditions/Loaded boundary");
      // one condition per DoF: a loaded DoF that is also held fixed (an edge
      // shared by a fixed and the loaded face, a pinned vertex on the loaded
      // face) would silently change the test
      std::vector<global_dof_index> fixed = d.fixed, both;
      std::sort(fixed.begin(), fixed.end());
      std::set_intersection(fixed.begin(),
                            fixed.end(),
                            d.loaded.begin(),
                            d.loaded.end(),
                            std::back_inserter(both));
      if (Utilities::MPI::sum(both.size(), sim.comm) > 0)
        throw Agreed<std::invalid_argument>(
          "entries 'Boundary conditions/Fixed' or 'Pinned points' and "
          "'Loaded boundary' = " +
          std::to_string(bc.loaded_boundary) + ": " +
          std::to_string(Utilities::MPI::sum(both.size(), sim.comm)) +
          " degree(s) of freedom along " +
          std::string(1, char('x' + bc.loaded_component)) +
          " are both fixed and loaded; a degree of freedom takes one "
          "condition (fix the other components, or other boundaries)");
      return d;
    }

    // The uniaxial measurements take length, cross-section and lateral
    // planes from the bounding box: the specimen must be a box, and the
    // loaded boundary one of its faces normal to the load.
    bool
    check_box_specimen(const Simulation &sim)
    {
      const auto  &info   = sim.mesh_info;
      const auto  &bc     = sim.prm.boundary_conditions;
      const double box_volume = (info.upper[0] - info.lower[0]) *
                                (info.upper[1] - info.lower[1]) *
                                (info.upper[2] - info.lower[2]);
      if (std::abs(info.total_volume - box_volume) > 1e-6 * box_volume)
        {
          std::ostringstream m;
          m << sim.prm.problem.type << ": the specimen (" << info.source
            << ", volume " << info.total_volume
            << " m^3) is not a box: its bounding box holds " << box_volume
            << " m^3. The apparent constants and the nominal stress are "
               "defined for a box-shaped specimen (length, cross-section and "
               "lateral faces from the bounding box)";
          throw Agreed<std::invalid_argument>(m.str());
        }
      const unsigned int k   = bc.loaded_component;
      const double       tol = 1e-8 * info.lower.distance(info.upper);
      unsigned int       off_plane = 0, on_upper = 0, on_lower = 0;
      for (const auto &cell : sim.layout->dof_handler().active_cell_iterators())
        if (cell->is_locally_owned())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() &&
                cell->face(f)->boundary_id() == bc.loaded_boundary)
              for (const auto v : cell->face(f)->vertex_indices())
                {
                  const double c = cell->face(f)->vertex(v)[k];
                  if (std::abs(c - info.upper[k]) <= tol)
                    ++on_upper;
                  else if (std::abs(c - info.lower[k]) <= tol)
                    ++on_lower;
                  else
                    ++off_plane;
                }
      off_plane = Utilities::MPI::sum(off_plane, sim.comm);
      on_upper  = Utilities::MPI::sum(on_upper, sim.comm);
      on_lower  = Utilities::MPI::sum(on_lower, sim.comm);
      if (off_plane > 0 || (on_upper > 0 && on_lower > 0))
        throw Agreed<std::invalid_argument>(
          "entry 'Boundary conditions/Loaded boundary' = " +
          std::to_string(bc.loaded_boundary) +
          ": the loaded boundary must be a face of the specimen's bounding "
          "box normal to 'Loaded component' = " +
          std::string(1, char('x' + k)) + "; " + std::to_string(off_plane) +
          " of its face vertices lie off the planes " +
          std::string(1, char('x' + k)) + " = min or max");
      return true;
    }

    // What both problems set up: the Dirichlet DoFs, the solver, the
    // displacement, and the specimen's length along the load and its
    // cross-section from the bounding box.
    struct Specimen
    {
      explicit Specimen(Simulation &sim)
        : box_checked(check_box_specimen(sim))
        , solver(*sim.lattice,
                 sim.prm.solver,
                 dirichlet_dofs(sim),
                 sim.log,
                 sim.prm.output.verbosity)
        , u(sim.layout->make_vector())
      {
        const unsigned int k = sim.prm.boundary_conditions.loaded_component;
        length               = sim.mesh_info.upper[k] - sim.mesh_info.lower[k];
        area                 = 1.;
        for (unsigned int d = 0; d < 3; ++d)
          if (d != k)
            area *= sim.mesh_info.upper[d] - sim.mesh_info.lower[d];
      }

      bool                  box_checked;
      solvers::StaticSolver solver;
      lattice::Vector       u;
      double                length, area;
    };

    void
    record_path(io::Json                      &results,
                const solvers::PathStatistics &s,
                const solvers::StaticSolver   &solver)
    {
      results["load_steps"] = s.steps;
      results["cutbacks"] = s.cutbacks;
      results["newton_iterations"] = s.newton_iterations;
      results["linear_iterations"] = s.linear_iterations;
      results["last_newton_residual_history"] = solver.residual_history();
      const auto &t     = solver.timings();
      io::Json   &times = results["timings_rank0"];
      times["assembly_s"] = t.assembly;
      times["assemblies"] = t.n_assemblies;
      times["linear_solve_s"] = t.linear;
      times["residual_s"] = t.residual;
      times["residual_evaluations"] = t.n_residuals;
    }
  } // namespace

  void
  run_calibration_check(Simulation      &sim,
                        io::Json        &results,
                        RegressionLines &regression)
  {
    const auto             &prm = sim.prm;
    const auto             &bc  = prm.boundary_conditions;
    Specimen                specimen(sim);
    auto                   &solver = specimen.solver;
    auto                   &u      = specimen.u;
    solvers::PathStatistics stats;
    sim.log << "Calibration check: displacement " << bc.prescribed_displacement
            << " m on boundary " << bc.loaded_boundary << " along "
            << char('x' + bc.loaded_component) << std::endl;
    if (!solver.follow_load_path(
          bc.prescribed_displacement,
          prm.solver.load_steps,
          u,
          [](double, const lattice::Vector &) { return true; },
          stats))
      throw Agreed<std::runtime_error>(
        "the calibration check did not converge; see the Newton report above "
        "(Solver/Max Newton iterations, Solver/Linear solver)");

    const double length = specimen.length, area = specimen.area;
    const double strain = bc.prescribed_displacement / length;
    const double force  = solver.reaction(u);
    const double E      = force / area / strain;
    results["apparent_young_modulus"] = E;
    regression.emplace_back("apparent_young_modulus_GPa",
                            fixed_format("%.4f", E / 1e9));
    std::vector<double> nus;
    const unsigned int  k = bc.loaded_component;
    for (unsigned int l = 0; l < 3; ++l)
      if (l != k)
        {
          // the vertices on the bounding box's lateral planes (spec §5)
          const double lo =
            sim.mean(u, sim.plane_dofs(l, sim.mesh_info.lower[l], l));
          const double hi =
            sim.mean(u, sim.plane_dofs(l, sim.mesh_info.upper[l], l));
          const double width = sim.mesh_info.upper[l] - sim.mesh_info.lower[l];
          const double nu    = -(hi - lo) / width / strain;
          const std::string name =
            std::string("apparent_poisson_ratio_") + char('x' + l);
          results[name] = nu;
          regression.emplace_back(name, fixed_format("%.5f", nu));
          nus.push_back(nu);
        }
    results["apparent_poisson_ratio"] = 0.5 * (nus[0] + nus[1]);
    results["n_cells"] = sim.mesh_info.n_cells;
    results["reaction_force"] = force;
    // Clapeyron: W = F delta / 2 for a linear response (a check of energy,
    // forces and reaction against each other)
    results["strain_energy"] = solver.strain_energy(u);
    results["work_of_load"] = 0.5 * force * bc.prescribed_displacement;
    record_path(results, stats, solver);
    regression.emplace_back("n_cells", std::to_string(sim.mesh_info.n_cells));
    std::string ids;
    for (const auto id : sim.mesh_info.material_ids)
      ids += (ids.empty() ? "" : ",") + std::to_string(id);
    regression.emplace_back("material_ids", ids);
    sim.log << "  E* = " << E / 1e9 << " GPa (input "
            << prm.material.default_material.young_modulus / 1e9 << "), nu_"
            << char('x' + (k == 0 ? 1 : 0)) << "* = " << nus[0] << ", nu_"
            << char('x' + (k == 2 ? 1 : 2)) << "* = " << nus[1] << " (input "
            << prm.material.default_material.poisson_ratio << ")" << std::endl;

    if (prm.mesh.input_file.empty())
      sim.log
        << "  (the built-in box's regular tetrahedra are far from the ideal cell of "
           "the calibration: expect nu* well below nu; unstructured Gmsh meshes "
           "give nu* 3-10 % below nu, see parameters/calibration_check.prm)"
        << std::endl;
    if (prm.output.write_vtu)
      {
        io::FieldOutput vtu(prm.output, sim.comm, sim.mesh_info.n_cells);
        auto          ug = sim.layout->make_ghosted_vector();
        ug               = u;
        vtu.write(*sim.lattice, ug, 1, bc.prescribed_displacement);
      }
  }

  bool
  run_stress_strain(Simulation      &sim,
                    io::Json        &results,
                    RegressionLines &regression)
  {
    const auto  &prm = sim.prm;
    const auto  &bc  = prm.boundary_conditions;
    Specimen     specimen(sim);
    auto        &solver = specimen.solver;
    auto        &u      = specimen.u;
    auto         ug     = sim.layout->make_ghosted_vector();
    const double length = specimen.length, area = specimen.area;

    std::unique_ptr<io::FieldOutput> vtu;
    if (prm.output.write_vtu)
      vtu = std::make_unique<io::FieldOutput>(prm.output,
                                              sim.comm,
                                              sim.mesh_info.n_cells);
    std::vector<std::pair<double, double>> curve{{0., 0.}};
    double                                 peak = 0., strain_at_peak = 0.;
    bool                                   past_peak   = false;
    unsigned int                           step        = 0;
    auto                                   write_curve = [&]() {
      io::on_root(sim.comm, [&]() {
        io::write_file_atomically(prm.output.directory + "/stress_strain.csv",
                                  [&](std::ostream &o) {
                                    o << "nominal_strain,nominal_stress_Pa\n"
                                      << std::setprecision(10);
                                    for (const auto &p : curve)
                                      o << p.first << ',' << p.second << '\n';
                                  });
      });
    };
    sim.log << "Stress-strain: up to " << bc.prescribed_displacement / length
            << " strain in " << prm.solver.load_steps << " steps" << std::endl;
    if (vtu)
      {
        ug = u;
        vtu->write(*sim.lattice, ug, 0, 0.);
      }
    solvers::PathStatistics stats;
    const bool              followed = solver.follow_load_path(
      bc.prescribed_displacement,
      prm.solver.load_steps,
      u,
      [&](const double value, const lattice::Vector &uu) {
        ++step;
        const double strain = value / length;
        const double stress = solver.reaction(uu) / area;
        curve.emplace_back(strain, stress);
        if (stress > peak)
          peak = stress, strain_at_peak = strain;
        else if (stress < peak)
          past_peak = true;
        sim.log << "    strain " << std::setprecision(5) << strain
                << "  stress " << stress / 1e6 << " MPa" << std::endl;
        write_curve();
        if (vtu && step % prm.output.vtu_interval == 0)
          {
            ug = uu;
            vtu->write(*sim.lattice, ug, step, strain);
          }
        return !(past_peak &&
                 stress < prm.problem.stop_fraction_after_peak * peak);
      },
      stats);
    write_curve();
    results["peak_stress"] = peak;
    results["strain_at_peak"] = strain_at_peak;
    if (const auto hex = prm.mesh.box_hexahedron();
        hex && prm.material.potential_type == "nonlinear")
      {
        // the built-in box's strength along the load axis, derived from its
        // lattice (model/box_lattice_strength.h): what its peak should be
        const auto           &m = prm.material.default_material;
        std::array<double, 3> axis{};
        axis[bc.loaded_component]   = 1.;
        const model::UniaxialPeak p = model::box_lattice_uniaxial_peak(
          model::NonlinearSW(m.shape, m.stretch),
          m.young_modulus,
          m.poisson_ratio,
          *hex,
          axis);
        results["box_lattice_peak_stress"] = p.stress;
        sim.log << "  the box lattice's homogeneous peak (Cauchy-Born): "
                << p.stress / 1e6 << " MPa at strain " << p.strain
                << std::endl;
      }
    results["past_peak"] = past_peak;
    results["load_path_completed"] = followed;
    results["n_cells"] = sim.mesh_info.n_cells;
    record_path(results, stats, solver);
    regression.emplace_back("peak_stress_MPa",
                            fixed_format("%.3f", peak / 1e6));
    regression.emplace_back("strain_at_peak_1e-3",
                            fixed_format("%.3f", strain_at_peak * 1e3));
    regression.emplace_back("past_peak", past_peak ? "yes" : "no");
    sim.log << "  peak stress " << peak / 1e6 << " MPa at strain "
            << strain_at_peak << (past_peak ? "" : " (the peak was not passed)")
            << std::endl;
    return past_peak;
  }
} // namespace clbc::problems
