// One explicit step against the force loop alone, inside the application:
// the built-in box (5 tetrahedra per hexahedron) or a Gmsh mesh, distributed
// over the MPI ranks, the lattice with its flat arrays, the explicit solver
// with a small random initial velocity (every bond loaded, none broken), no
// loads. Timed, interleaved in rounds so the machine's drift hits both alike:
//   forces  Lattice::add_internal_forces on the current positions (the loop
//           alone: no gather, no scatter, no communication)
//   step    ExplicitSolver::step(false): update, ghost exchange of u, gather,
//           forces, scatter, compress of f, accelerations, the per-step
//           finite-value check (one allreduce); no stability check, crack
//           check or output
//   check   ExplicitSolver::stable_time_step(): the stability watch's full
//           check, every cell's stiffness bound (every 'Stability check
//           interval' steps in a run)
// Reports the medians in ns per cell-step and core (time x ranks / cells).
//
//   mpirun -np R build/benchmarks/bench_explicit_step <hexes per side |
//   mesh.msh | NAME_*.msh> [steps] [rounds] [node ordering] [double|single]
// (NAME_*.msh: a mesh split by gmsh -part N -part_split, read part by part)
// (node ordering: a Mesh/Node ordering value, default space-filling curve;
// double|single: Potential/Reference cosine precision, default double)
#include <clbc/io/files.h>
#include <clbc/lattice/dof_layout.h>
#include <clbc/lattice/lattice.h>
#include <clbc/loads/dynamic_loads.h>
#include <clbc/mesh/mesh_builder.h>
#include <clbc/mesh/mesh_distribution.h>
#include <clbc/mesh/mesh_parts.h>
#include <clbc/mesh/triangulation.h>
#include <clbc/problems/problem_parameters.h>
#include <clbc/solvers/explicit_solver.h>
#include <clbc/utilities/memory_usage.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>

using namespace dealii;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                   comm = MPI_COMM_WORLD;
  const bool root = Utilities::MPI::this_mpi_process(comm) == 0;
  if (argc < 2)
    {
      if (root)
        std::cerr << "usage: bench_explicit_step <hexes per side | mesh.msh> "
                     "[steps per round] [rounds]\n";
      return 1;
    }
  const std::string what   = argv[1];
  const int         steps  = argc > 2 ? std::atoi(argv[2]) : 20;
  const int         rounds = argc > 3 ? std::atoi(argv[3]) : 7;

  ParameterHandler handler;
  clbc::problems::Parameters::declare_parameters(handler);
  handler.enter_subsection("Mesh");
  if (what.find(".msh") != std::string::npos)
    {
      handler.set("Input file", what);
      handler.set("Degenerate cell tolerance", "0");
    }
  else
    handler.set("Box subdivisions", what + ", " + what + ", " + what);
  if (argc > 4)
    handler.set("Node ordering", std::string(argv[4]));
  handler.leave_subsection();
  handler.enter_subsection("Material");
  handler.set("Young modulus", "50e9");
  handler.leave_subsection();
  handler.enter_subsection("Potential");
  handler.set("Cut-off", "1.0114");
  if (argc > 5) // double or single
    handler.set("Reference cosine precision", std::string(argv[5]));
  handler.leave_subsection();
  handler.enter_subsection("Problem"); // an explicit step's parameters
  handler.set("Type", "dynamic fracture");
  handler.leave_subsection();
  handler.enter_subsection("Loads");
  handler.set(
    "Initial velocity",
    "0.01*sin(1e3*x+2e3*y); 0.01*cos(3e3*y-1e3*z); 0.01*sin(2e3*z+x)");
  handler.leave_subsection();
  clbc::problems::Parameters prm;
  prm.parse_parameters(handler, "");

  // the set-up, stage by stage: wall time and memory (collective)
  const auto t_setup  = std::chrono::steady_clock::now();
  const auto n_ranks_ = Utilities::MPI::n_mpi_processes(comm);
  auto       stage    = [&](const char *what) {
    const auto m = clbc::utilities::memory_usage(comm);
    if (root)
      std::cout << "set-up: " << what << " after "
                << std::chrono::duration<double>(
                     std::chrono::steady_clock::now() - t_setup)
                     .count()
                << " s, " << clbc::utilities::to_string(m, n_ranks_) << "\n"
                << std::flush;
  };
  clbc::mesh::SerialMesh                       serial;
  clbc::mesh::MeshInfo                         info;
  clbc::mesh::Triangulation                    tria(comm);
  if (clbc::mesh::is_part_pattern(what)) // split by Gmsh: read part by part
    {
      // read_parts, stage by stage
      auto part = clbc::mesh::read_mesh_part(prm.mesh.input_file_resolved,
                                             0.,
                                             false,
                                             comm,
                                             info);
      stage("parts read, ghost layers found");
      auto description = clbc::mesh::make_description(part, comm);
      part             = clbc::mesh::MeshPart();
      stage("descriptions made");
      tria.create_triangulation(description);
      stage("distributed (deal.II's create_triangulation)");
    }
  else
    {
      // on_root: a mesh that cannot be read ends every rank, not rank 0
      clbc::io::on_root(comm, [&]() {
        serial = clbc::mesh::make_serial_mesh(prm.mesh, ".");
      });
      stage("serial mesh read");
      clbc::io::on_root(comm, [&]() {
        info = clbc::mesh::check_cells(serial, 0., "benchmark");
      });
      info = Utilities::MPI::broadcast(comm, info, 0);
      stage("cells checked");
      clbc::mesh::distribute(serial, tria, prm.mesh.partitioner);
      stage("distributed");
    }
  const clbc::lattice::DofLayout layout(
    tria, clbc::lattice::node_ordering(prm.mesh.node_ordering));
  stage("DoFs numbered");
  clbc::lattice::Lattice lat(layout, prm.material, info.material_ids);
  stage("lattice built");
  const clbc::loads::DynamicLoads loads(
    prm.loads, layout, [](const auto &, unsigned int, const std::string &) {
      return std::vector<clbc::lattice::global_dof_index>();
    });
  clbc::solvers::ExplicitSolver probe(lat, loads, 1.);
  probe.initialize();
  const double                  dt = 0.5 * probe.stable_time_step().dt;
  clbc::solvers::ExplicitSolver solver(lat, loads, dt);
  solver.initialize();
  stage("explicit solver ready (two: the stable-step probe and the timed one)");
  for (int s = 0; s < 5; ++s) // warm-up
    solver.step(false);

  const double        n_cells = info.n_cells;
  const double        n_ranks = Utilities::MPI::n_mpi_processes(comm);
  std::vector<double> x       = solver.positions(), f(x.size());
  auto                timed   = [&](auto &&fn) {
    MPI_Barrier(comm);
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 0; s < steps; ++s)
      fn();
    MPI_Barrier(comm);
    return 1e9 *
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
             .count() *
           n_ranks / (n_cells * steps);
  };
  std::vector<double> t_forces, t_step, ratio, t_check, check_ratio;
  for (int r = 0; r < rounds; ++r)
    {
      t_forces.push_back(timed([&]() {
        std::fill(f.begin(), f.end(), 0.);
        lat.add_internal_forces(x.data(), f.data(), false);
      }));
      t_step.push_back(timed([&]() { solver.step(false); }));
      ratio.push_back(t_step.back() / t_forces.back());
      t_check.push_back(timed([&]() { solver.stable_time_step(); }));
      check_ratio.push_back(t_check.back() / t_forces.back());
    }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  if (!solver.state_is_finite())
    {
      if (root)
        std::cerr << "the benchmark state is not finite\n";
      return 1;
    }
  // the ghost exchange per step: u imported (n_ghost values received,
  // n_import sent), forces sent back (the reverse), 8 bytes each
  const auto  &part  = *layout.partitioner();
  const double sent  = 8. * (part.n_import_indices() + part.n_ghost_indices());
  const auto   bytes = Utilities::MPI::min_max_avg(sent, comm);
  const auto   cells_here =
    Utilities::MPI::min_max_avg(double(lat.arrays().n_cells()), comm);
  // the edge records in use (slots reused once their cells are done)
  const clbc::model::TetLattice &tl = lat.arrays();
  if (root)
    std::cout << "edge records on rank 0: " << tl.n_record_slots
              << " slots for " << tl.n_edges() << " edges ("
              << 64. * tl.n_record_slots / 1024. << " KiB)\n";
  if (root)
    std::cout << "cells per rank " << cells_here.min << "-" << cells_here.max
              << ", ghost exchange per step and rank: " << bytes.avg
              << " bytes sent (max " << bytes.max << ") and as many received\n";
  if (root)
    std::cout << "cells " << info.n_cells << ", ranks " << n_ranks
              << ", steps/round " << steps << ", rounds " << rounds << "\n"
              << "force loop alone: " << median(t_forces)
              << " ns per cell-step and core (min "
              << *std::min_element(t_forces.begin(), t_forces.end()) << ")\n"
              << "explicit step:    " << median(t_step)
              << " ns per cell-step and core (min "
              << *std::min_element(t_step.begin(), t_step.end()) << ")\n"
              << "step / force loop (median of rounds): " << median(ratio)
              << "\n"
              << "full stability check: " << median(t_check)
              << " ns per cell and core (min "
              << *std::min_element(t_check.begin(), t_check.end())
              << "), in force passes (median of rounds): "
              << median(check_ratio) << "\n";
  return 0;
}
