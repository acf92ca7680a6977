// The peer, side by side (issue 6 point 3): the application's lattice on a
// Gmsh mesh, written as a LAMMPS system (benchmarks/peer/lammps_data.h), and
// our own explicit step timed on the same mesh. Driven by
// benchmarks/peer/run_lammps_comparison.py; one rank (LAMMPS runs on one core
// too and the data file is the whole mesh).
//
//   bench_peer write <mesh.msh> <dir> [steps]
//     With the LINEAR potential: writes to <dir>
//       deformed.data   the LAMMPS data file at a random deformed state
//                       (fixed seed, displacements 1e-4 of the shortest edge)
//       forces_ours.txt our internal forces there (id fx fy fz, N)
//       start.dump      the reference state and the initial velocity (a LAMMPS
//                       dump for read_dump)
//       final_ours.txt  our positions after <steps> explicit steps from there
//       info.txt        cells, atoms, bonds, angles, dt, steps
//   bench_peer time <mesh.msh> [steps] [rounds] [dt] [nonlinear|linear]
//     With the NONLINEAR potential (or the one named): the force loop alone
//     and ExplicitSolver::step, <rounds> rounds of <steps> calls each,
//     interleaved; prints the medians in ns per cell-step (time x ranks /
//     (cells x steps)). dt defaults to half the stable step.
//
// Both use the material of bench_explicit_step (E = 50 GPa, nu = 0.2,
// rho = 2400 kg/m^3, Case I cut-off 1.0114) and its initial velocity field.
#include <clbc/io/files.h>
#include <clbc/lattice/dof_layout.h>
#include <clbc/lattice/lattice.h>
#include <clbc/loads/dynamic_loads.h>
#include <clbc/mesh/mesh_builder.h>
#include <clbc/mesh/mesh_distribution.h>
#include <clbc/mesh/triangulation.h>
#include <clbc/problems/problem_parameters.h>
#include <clbc/solvers/explicit_solver.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <random>
#include <string>

#include "peer/lammps_data.h"

using namespace dealii;

namespace
{
  // The application's objects on one mesh with one potential type.
  struct Setup
  {
    clbc::problems::Parameters                                    prm;
    clbc::mesh::SerialMesh                                        serial;
    clbc::mesh::MeshInfo                                          info;
    std::unique_ptr<clbc::mesh::Triangulation>                    tria;
    std::unique_ptr<clbc::lattice::DofLayout>                     layout;
    std::unique_ptr<clbc::lattice::Lattice>                       lat;
    std::unique_ptr<clbc::loads::DynamicLoads>                    loads;

    Setup(const std::string &mesh, const std::string &potential_type)
    {
      ParameterHandler handler;
      clbc::problems::Parameters::declare_parameters(handler);
      handler.enter_subsection("Mesh");
      handler.set("Input file", mesh);
      handler.set("Degenerate cell tolerance", "0");
      handler.leave_subsection();
      handler.enter_subsection("Material");
      handler.set("Young modulus", "50e9");
      handler.leave_subsection();
      handler.enter_subsection("Potential");
      handler.set("Type", potential_type);
      handler.set("Cut-off", "1.0114");
      handler.leave_subsection();
      handler.enter_subsection("Loads");
      handler.set("Initial velocity",
                  "0.01*sin(1e3*x+2e3*y); 0.01*cos(3e3*y-1e3*z); "
                  "0.01*sin(2e3*z+x)");
      handler.leave_subsection();
      prm.parse_parameters(handler, "");

      const MPI_Comm comm = MPI_COMM_WORLD;
      serial              = clbc::mesh::make_serial_mesh(prm.mesh, ".");
      info                = clbc::mesh::check_cells(serial, 0., "benchmark");
      tria                = std::make_unique<clbc::mesh::Triangulation>(comm);
      clbc::mesh::distribute(serial, *tria, prm.mesh.partitioner);
      layout = std::make_unique<clbc::lattice::DofLayout>(
        *tria, clbc::lattice::node_ordering(prm.mesh.node_ordering));
      lat   = std::make_unique<clbc::lattice::Lattice>(*layout,
                                                     prm.material,
                                                     info.material_ids);
      loads = std::make_unique<clbc::loads::DynamicLoads>(
        prm.loads,
        *layout,
        [](const auto &, unsigned int, const std::string &) {
          return std::vector<clbc::lattice::global_dof_index>();
        });
    }

    double
    stable_dt()
    {
      clbc::solvers::ExplicitSolver probe(*lat, *loads, 1.);
      probe.initialize();
      return probe.stable_time_step().dt;
    }

    // Owned entries of a distributed vector per particle (3 each).
    std::vector<double>
    per_node(const clbc::lattice::DistributedVector &v) const
    {
      const auto         &lid = layout->node_local_index();
      std::vector<double> out(lid.size());
      for (unsigned int i = 0; i < lid.size(); ++i)
        out[i] = v.local_element(lid[i]);
      return out;
    }
  };

  void
  write_vectors(const std::string         &path,
                const std::string         &header,
                const std::vector<double> &a,
                const std::vector<double> *b = nullptr)
  {
    clbc::io::write_file_atomically(path, [&](std::ostream &out) {
      out << header;
      char line[256];
      for (std::size_t i = 0; i < a.size() / 3; ++i)
        {
          int n = std::snprintf(line,
                                sizeof(line),
                                "%zu %.17g %.17g %.17g",
                                i + 1,
                                a[3 * i],
                                a[3 * i + 1],
                                a[3 * i + 2]);
          if (b != nullptr)
            std::snprintf(line + n,
                          sizeof(line) - n,
                          " %.17g %.17g %.17g",
                          (*b)[3 * i],
                          (*b)[3 * i + 1],
                          (*b)[3 * i + 2]);
          out << line << '\n';
        }
    });
  }

  int
  write_inputs(const std::string &mesh, const std::string &dir, int steps)
  {
    Setup               s(mesh, "linear");
    const auto         &arrays = s.lat->arrays();
    const auto         &X      = arrays.X;
    const auto          n      = arrays.n_nodes;
    const auto          bonds  = clbc::peer::harmonic_bonds(arrays);
    const auto          angles = clbc::peer::harmonic_angles(arrays);
    std::vector<double> mass(n);
    {
      const auto m = s.per_node(s.lat->lumped_mass());
      for (unsigned int i = 0; i < n; ++i)
        mass[i] = m[3 * i];
    }

    // a random deformed state: every component uniform in +-1e-4 of the
    // shortest edge (small against every bond, so the linear lattice is in
    // its range and no angle is near 0 or 180 degrees)
    const double    min_l0 = 1. / *std::max_element(arrays.edge_inv_l0.begin(),
                                                 arrays.edge_inv_l0.end());
    const double    max_l0 = 1. / *std::min_element(arrays.edge_inv_l0.begin(),
                                                 arrays.edge_inv_l0.end());
    std::mt19937_64 rng(20261213);
    std::uniform_real_distribution<double> uniform(-1., 1.);
    std::vector<double>                    x(X.size()), f(X.size(), 0.);
    for (unsigned int i = 0; i < X.size(); ++i)
      x[i] = X[i] + 1e-4 * min_l0 * uniform(rng);
    s.lat->add_internal_forces(x.data(), f.data(), false);

    clbc::io::ensure_directory(dir, "output directory");
    double lo = X[0], hi = X[0];
    for (const double c : X)
      lo = std::min(lo, c), hi = std::max(hi, c);
    clbc::io::write_file_atomically(
      dir + "/deformed.data", [&](std::ostream &out) {
        clbc::peer::write_lammps_data(
          out, bonds, angles, x, mass, {}, 0.1 * (hi - lo));
      });
    write_vectors(dir + "/forces_ours.txt", "# id fx fy fz (N)\n", f);

    // the same explicit run in both codes: reference state, the initial
    // velocity, `steps` steps of half the stable step
    const double                  dt = 0.5 * s.stable_dt();
    clbc::solvers::ExplicitSolver solver(*s.lat, *s.loads, dt);
    solver.initialize();
    const auto v0 = s.per_node(solver.velocity());
    {
      std::string header = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" +
                           std::to_string(n) + "\nITEM: BOX BOUNDS ff ff ff\n";
      char bounds[128];
      std::snprintf(bounds, sizeof(bounds), "%.17g %.17g\n", lo, hi);
      for (int c = 0; c < 3; ++c)
        header += bounds;
      header += "ITEM: ATOMS id x y z vx vy vz\n";
      write_vectors(dir + "/start.dump", header, X, &v0);
    }
    for (int k = 0; k < steps; ++k)
      solver.step(false);
    if (!solver.state_is_finite())
      {
        std::cerr << "bench_peer: the linear run is not finite\n";
        return 1;
      }
    write_vectors(dir + "/final_ours.txt",
                  "# id x y z (m) after " + std::to_string(steps) + " steps\n",
                  solver.positions());

    clbc::io::write_file_atomically(dir + "/info.txt", [&](std::ostream &out) {
      char line[512];
      std::snprintf(line,
                    sizeof(line),
                    "cells %u\natoms %u\nbonds %zu\nangles %zu\ndt %.17g\n"
                    "steps %d\nmin_edge %.17g\nmax_edge %.17g\n",
                    arrays.n_cells(),
                    n,
                    bonds.size(),
                    angles.size(),
                    dt,
                    steps,
                    min_l0,
                    max_l0);
      out << line;
    });
    std::cout << "wrote " << dir << ": " << arrays.n_cells() << " cells, " << n
              << " atoms, " << bonds.size() << " bonds, " << angles.size()
              << " angles, dt " << dt << " s\n";
    return 0;
  }

  int
  time_ours(const std::string &mesh,
            int                steps,
            int                rounds,
            double             dt,
            const std::string &potential_type)
  {
    Setup s(mesh, potential_type);
    if (!(dt > 0.))
      dt = 0.5 * s.stable_dt();
    clbc::solvers::ExplicitSolver solver(*s.lat, *s.loads, dt);
    solver.initialize();
    for (int k = 0; k < 5; ++k) // warm-up
      solver.step(false);

    const MPI_Comm      comm    = MPI_COMM_WORLD;
    const double        n_cells = s.info.n_cells;
    const double        n_ranks = Utilities::MPI::n_mpi_processes(comm);
    std::vector<double> x       = solver.positions(), f(x.size());
    auto                timed   = [&](auto &&fn) {
      MPI_Barrier(comm);
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < steps; ++k)
        fn();
      MPI_Barrier(comm);
      return 1e9 *
             std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                           t0)
               .count() *
             n_ranks / (n_cells * steps);
    };
    std::vector<double> t_forces, t_step;
    for (int r = 0; r < rounds; ++r)
      {
        t_forces.push_back(timed([&]() {
          std::fill(f.begin(), f.end(), 0.);
          s.lat->add_internal_forces(x.data(), f.data(), false);
        }));
        t_step.push_back(timed([&]() { solver.step(false); }));
      }
    if (!solver.state_is_finite())
      {
        std::cerr << "bench_peer: the nonlinear run is not finite\n";
        return 1;
      }
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    std::cout << potential_type << " potential, cells " << s.info.n_cells
              << " ranks " << n_ranks << " steps " << steps << " rounds "
              << rounds << " dt " << dt << "\nforce_loop_ns_per_cell_step "
              << median(t_forces) << "\nexplicit_step_ns_per_cell_step "
              << median(t_step) << "\n";
    return 0;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string                mode = argc > 1 ? argv[1] : "";
  if (Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) != 1 || argc < 3 ||
      (mode != "write" && mode != "time") || (mode == "write" && argc < 4) ||
      (mode == "time" && argc > 6 && std::string(argv[6]) != "nonlinear" &&
       std::string(argv[6]) != "linear"))
    {
      std::cerr << "usage (one rank):\n"
                   "  bench_peer write <mesh.msh> <dir> [steps]\n"
                   "  bench_peer time <mesh.msh> [steps] [rounds] [dt] "
                   "[nonlinear|linear]\n";
      return 1;
    }
  try
    {
      if (mode == "write")
        return write_inputs(argv[2],
                            argv[3],
                            argc > 4 ? std::atoi(argv[4]) : 100);
      return time_ours(argv[2],
                       argc > 3 ? std::atoi(argv[3]) : 100,
                       argc > 4 ? std::atoi(argv[4]) : 3,
                       argc > 5 ? std::atof(argv[5]) : 0.,
                       argc > 6 ? argv[6] : "nonlinear");
    }
  catch (const std::exception &e)
    {
      std::cerr << "bench_peer: " << e.what() << "\n";
      return 1;
    }
}
