// The force loop on a real unstructured mesh, inside the application's data
// structures: a Gmsh mesh read through deal.II, the Lattice built on it (DoFs,
// Cuthill-McKee, flat arrays), then timed:
//   pure     model::add_internal_forces on the lattice arrays
//   lattice  Lattice::gradient (gather from the ghosted Trilinos vector, the
//            loop, scatter into the distributed vector)
//
//   mpirun -np 1 build/benchmarks/bench_lattice mesh.msh [repetitions]
// (mesh.msh e.g. from benchmarks/calibration_check.sh:
// output/benchmarks/mesh_0.035/cube.msh)
#include <clbc/io/files.h>
#include <clbc/lattice/lattice.h>
#include <clbc/mesh/mesh_builder.h>
#include <clbc/mesh/mesh_distribution.h>
#include <clbc/mesh/triangulation.h>
#include <clbc/problems/problem_parameters.h>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <iostream>

using namespace dealii;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (argc < 2)
    {
      std::cerr << "usage: bench_lattice mesh.msh [repetitions]\n";
      return 1;
    }
  const int        reps = argc > 2 ? std::atoi(argv[2]) : 20;
  ParameterHandler handler;
  clbc::problems::Parameters::declare_parameters(handler);
  handler.enter_subsection("Mesh");
  handler.set("Input file", std::string(argv[1]));
  handler.set("Boundary ids", "bounding box");
  handler.leave_subsection();
  handler.enter_subsection("Material");
  handler.set("Young modulus", "50e9");
  handler.leave_subsection();
  handler.enter_subsection("Potential");
  handler.set("Cut-off", "1.0114");
  handler.leave_subsection();
  clbc::problems::Parameters prm;
  prm.parse_parameters(handler, "");

  clbc::mesh::SerialMesh serial; // rank 0's alone counts
  clbc::io::on_root(MPI_COMM_WORLD, [&]() {
    serial = clbc::mesh::make_serial_mesh(prm.mesh, ".");
  });
  clbc::mesh::Triangulation tria(MPI_COMM_WORLD);
  clbc::mesh::distribute(serial, tria, prm.mesh.partitioner);
  const clbc::lattice::DofLayout layout(
    tria, clbc::lattice::node_ordering(prm.mesh.node_ordering));
  clbc::lattice::Lattice lat(layout, prm.material, {0});

  // a small uniform stretch: every bond in the cut-off's range, none broken
  auto u = layout.make_vector();
  for (const auto d : layout.locally_owned_dofs())
    u(d) = 1e-4 * (d % 3 == 2 ? 1. : -0.2) * (d % 7) / 7.;
  u.compress(VectorOperation::insert);
  auto ug = layout.make_ghosted_vector();
  ug      = u;
  auto g  = layout.make_vector();

  const auto                    &A = lat.arrays();
  std::vector<double>            x(A.X), f(A.X.size());
  clbc::model::EdgeScratch       scratch;
  const clbc::model::NonlinearSW pot({12., 6., 1.0114, 0.8});
  auto                           time = [&](auto &&fn) {
    fn();
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r)
      fn();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
             .count() /
           reps;
  };
  const double t_pure = time([&]() {
    std::fill(f.begin(), f.end(), 0.);
    clbc::model::add_internal_forces(pot, A, x.data(), f.data(), scratch);
  });
  const double t_lat  = time([&]() { lat.gradient(ug, g); });
  const double n      = A.n_cells();
  std::cout << "cells " << A.n_cells() << ", nodes " << A.n_nodes
            << ", edges/cell " << A.n_edges() / n << "\n"
            << "pure force loop:    " << 1e9 * t_pure / n << " ns/cell\n"
            << "Lattice::gradient:  " << 1e9 * t_lat / n << " ns/cell\n";
  return 0;
}
