// The HDF5 + XDMF field output (FieldOutput with 'Output/Format = hdf5',
// NodeFieldOutput) read back with the project's HDF5 reader on a small box
// (3 x 2 x 2 hexahedra, 5 tetrahedra each), in blocks of 7 rows so that every
// rank writes several uneven blocks. Checked against the box itself, not
// against the writer's own numbering, so that 1 and 2 ranks must give the
// same mesh and fields: each vertex once (points = the box's vertices), the
// tetrahedra those of a serial deal.II box (compared as sets of vertex
// coordinates), positively oriented, every node's displacement and velocity
// the vector set at that node (exactly), the cell fields one per cell, the
// .xdmf naming the datasets with their sizes, and no temporary file left.
#include <clbc/io/field_output.h>
#include <clbc/io/hdf5_file.h>
#include <clbc/problems/simulation.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <set>
#include <sstream>

#include "test_files.h"

using namespace clbc;
using namespace dealii;

namespace
{
  const MPI_Comm     comm = MPI_COMM_WORLD;
  const unsigned int nx = 3, ny = 2, nz = 2;
  const Point<3>     upper(0.03, 0.02, 0.01);
  const std::size_t  n_vertices = (nx + 1) * (ny + 1) * (nz + 1);
  const std::size_t  n_cells    = 5 * nx * ny * nz;

  // the fields set at a node: exact in double, different per component
  std::array<double, 3>
  displacement_at(const double *X)
  {
    return {
      {1e-3 * X[0] + 2e-4 * X[1], -3e-4 * X[2], 5e-5 + 1e-4 * X[0] * X[1]}};
  }
  std::array<double, 3>
  velocity_at(const double *X)
  {
    return {{X[2], 2. * X[0], -X[1]}};
  }

  using Key = std::array<long long, 3>;
  Key
  key(const double *X)
  {
    // the coordinates in units of 1e-12 m: the same point from any source
    return {{std::llround(X[0] * 1e12),
             std::llround(X[1] * 1e12),
             std::llround(X[2] * 1e12)}};
  }

  struct Box
  {
    ParameterHandler                      handler;
    problems::Parameters                  prm;
    std::ostringstream                    sink;
    ConditionalOStream                    log{sink, false};
    std::unique_ptr<problems::Simulation> sim;

    explicit Box(const std::string &directory)
    {
      problems::Parameters::declare_parameters(handler);
      std::ostringstream in;
      in << "subsection Mesh\n  set Box upper corner = " << upper[0] << ", "
         << upper[1] << ", " << upper[2] << "\n  set Box subdivisions = " << nx
         << ", " << ny << ", " << nz
         << "\n  set Boundary ids = bounding box\nend\n"
         << "subsection Problem\n  set Type = dynamic fracture\nend\n"
         << "subsection Output\n  set Directory = " << directory
         << "\n  set Format = hdf5\nend\n";
      handler.parse_input_from_string(in.str());
      prm.parse_parameters(handler, ".");
      sim = std::make_unique<problems::Simulation>(prm, comm, log);
    }
  };
} // namespace

TEST(NodeFieldOutput, EachVertexOnceWithItsValues)
{
  const std::string d =
    test_files::directory("clbc_node_field_output_" +
                            std::to_string(
                              Utilities::MPI::n_mpi_processes(comm)),
                          comm);
  Box         box(d);
  const auto &layout = *box.sim->layout;
  const auto &X      = layout.reference_positions();

  auto u = layout.make_distributed_vector();
  auto v = layout.make_distributed_vector();
  for (unsigned int p = 0; p < layout.n_nodes(); ++p)
    for (unsigned int c = 0; c < 3; ++c)
      {
        const auto i = layout.node_local_index()[3 * p + c];
        if (i < u.locally_owned_size())
          {
            u.local_element(i) = displacement_at(&X[3 * p])[c];
            v.local_element(i) = velocity_at(&X[3 * p])[c];
          }
      }
  u.update_ghost_values();
  v.update_ghost_values();

  {
    io::FieldOutput out(box.prm.output, comm, n_cells);
    out.set_block_rows(7);
    out.write(*box.sim->lattice, u, v, 0, 0.);
    out.write(*box.sim->lattice, u, v, 3, 1.25e-7);
  }

  if (test_files::is_root(comm))
    {
      io::Hdf5File mesh(d + "/hdf5/solution_mesh.h5",
                        io::Hdf5File::Mode::read,
                        MPI_COMM_SELF);
      const auto   nodes = mesh.read_table("nodes", 3);
      const auto   cells = mesh.read_uint64_table("cells", 4);
      ASSERT_EQ(mesh.error(), "");
      ASSERT_EQ(nodes.size(), 3 * n_vertices) << "points = mesh vertices";
      ASSERT_EQ(cells.size(), 4 * n_cells);

      // each vertex once: n_vertices distinct points, those of the box
      std::set<Key> points;
      for (std::size_t k = 0; k < n_vertices; ++k)
        points.insert(key(&nodes[3 * k]));
      EXPECT_EQ(points.size(), n_vertices);
      for (unsigned int i = 0; i <= nx; ++i)
        for (unsigned int j = 0; j <= ny; ++j)
          for (unsigned int k = 0; k <= nz; ++k)
            {
              const double p[3] = {upper[0] * i / nx,
                                   upper[1] * j / ny,
                                   upper[2] * k / nz};
              EXPECT_EQ(points.count(key(p)), 1u)
                << p[0] << " " << p[1] << " " << p[2];
            }

      // the tetrahedra: valid indices, positive volumes that add up to the
      // box's, and the cells of a serial box as sets of vertices
      std::set<std::array<Key, 4>> got, expected;
      std::vector<char>            used(n_vertices, 0);
      double                       volume = 0.;
      for (std::size_t c = 0; c < n_cells; ++c)
        {
          std::array<Key, 4> cell;
          for (unsigned int a = 0; a < 4; ++a)
            {
              ASSERT_LT(cells[4 * c + a], n_vertices) << "cell " << c;
              used[cells[4 * c + a]] = 1;
              cell[a]                = key(&nodes[3 * cells[4 * c + a]]);
            }
          double e[3][3];
          for (unsigned int j = 0; j < 3; ++j)
            for (unsigned int k = 0; k < 3; ++k)
              e[j][k] = nodes[3 * cells[4 * c + j + 1] + k] -
                        nodes[3 * cells[4 * c] + k];
          const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                             e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                             e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
          EXPECT_GT(det, 0.) << "cell " << c << " is inverted or flat";
          volume += det / 6.;
          std::sort(cell.begin(), cell.end());
          got.insert(cell);
        }
      EXPECT_EQ(std::count(used.begin(), used.end(), 1),
                static_cast<long>(n_vertices));
      EXPECT_NEAR(volume, upper[0] * upper[1] * upper[2], 1e-12 * volume);
      Triangulation<3> serial;
      GridGenerator::subdivided_hyper_rectangle_with_simplices(serial,
                                                               {nx, ny, nz},
                                                               Point<3>(),
                                                               upper);
      for (const auto &cell : serial.active_cell_iterators())
        {
          std::array<Key, 4> c;
          for (unsigned int a = 0; a < 4; ++a)
            c[a] = key(&cell->vertex(a)[0]);
          std::sort(c.begin(), c.end());
          expected.insert(c);
        }
      EXPECT_EQ(got.size(), n_cells);
      EXPECT_TRUE(got == expected) << "the tetrahedra of the box";

      for (const unsigned int step : {0u, 3u})
        {
          char name[64];
          std::snprintf(name, sizeof(name), "/hdf5/solution_%05u.h5", step);
          io::Hdf5File f(d + name, io::Hdf5File::Mode::read, MPI_COMM_SELF);
          const auto   du = f.read_table("displacement", 3);
          const auto   dv = f.read_table("velocity", 3);
          ASSERT_EQ(f.error(), "") << name;
          ASSERT_EQ(du.size(), 3 * n_vertices);
          ASSERT_EQ(dv.size(), 3 * n_vertices);
          for (std::size_t k = 0; k < n_vertices; ++k)
            for (unsigned int c = 0; c < 3; ++c)
              {
                ASSERT_EQ(du[3 * k + c], displacement_at(&nodes[3 * k])[c])
                  << name << " node " << k << " component " << c;
                ASSERT_EQ(dv[3 * k + c], velocity_at(&nodes[3 * k])[c])
                  << name << " node " << k << " component " << c;
              }
          for (const auto &field : io::NodeFieldOutput::cell_field_names())
            {
              const auto values = f.read_table(field, 1);
              ASSERT_EQ(values.size(), n_cells) << field;
              if (field == "mpi_rank")
                {
                  std::set<double> ranks(values.begin(), values.end());
                  EXPECT_EQ(ranks.size(),
                            Utilities::MPI::n_mpi_processes(comm));
                }
              if (field == "broken_bonds")
                {
                  EXPECT_EQ(*std::max_element(values.begin(), values.end()),
                            0.);
                }
            }
          EXPECT_EQ(f.error(), "");
        }

      const std::string xdmf = test_files::content(d + "/solution.xdmf");
      EXPECT_NE(xdmf.find("NumberOfElements=\"" + std::to_string(n_cells) +
                          "\""),
                std::string::npos);
      EXPECT_NE(xdmf.find("Dimensions=\"" + std::to_string(n_vertices) +
                          " 3\" NumberType=\"Float\" Precision=\"8\" "
                          "Format=\"HDF\">hdf5/solution_mesh.h5:/nodes"),
                std::string::npos);
      EXPECT_NE(xdmf.find("hdf5/solution_00003.h5:/velocity"),
                std::string::npos);
      // the times to the last bit: close outputs stay apart
      const auto t = xdmf.rfind("<Time Value=\"");
      ASSERT_NE(t, std::string::npos);
      EXPECT_EQ(std::stod(xdmf.substr(t + 13)), 1.25e-7);
      for (const auto &e : std::filesystem::recursive_directory_iterator(d))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos)
          << e.path();
    }
}
