// The flat serial mesh and its distribution against deal.II's own path
// (GridIn::read_msh, GridTools::partition_triangulation,
// create_description_from_triangulation[_in_groups]): the same vertices,
// cells, material and boundary ids, partition, ghost layer and, on 2 ranks,
// the same fully distributed triangulation. Run on 1 and on 2 ranks.
#include <clbc/mesh/mesh_builder.h>
#include <clbc/mesh/mesh_distribution.h>
#include <clbc/mesh/msh_check.h>
#include <clbc/mesh/serial_mesh.h>
#include <clbc/mesh/triangulation.h>

#include <deal.II/base/mpi.h>
#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria_description.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

using namespace dealii;
using clbc::mesh::SerialMesh;

namespace
{
  std::string source_dir = CLBC_SOURCE_DIR;

  std::string
  mesh_file(const std::string &name)
  {
    return source_dir + "/tests/app/meshes/" + name;
  }

  // Writes `text` to a mesh file of this rank in the temporary directory.
  std::string
  write_temp_mesh(const std::string &name, const std::string &text)
  {
    const std::string file =
      (std::filesystem::temp_directory_path() /
       ("clbc_" + name + "_" +
        std::to_string(Utilities::MPI::this_mpi_process(MPI_COMM_WORLD)) +
        ".msh"))
        .string();
    std::ofstream(file) << text;
    return file;
  }

  // A copy of the v2 test mesh with every third tetrahedron's last two
  // nodes swapped (negative volume: GridIn turns such cells).
  std::string
  inverted_copy()
  {
    std::ifstream     in(mesh_file("block_physical.msh"));
    std::stringstream out;
    std::string       line;
    bool              elements = false;
    int               n_tets   = 0;
    while (std::getline(in, line))
      {
        if (line == "$Elements")
          elements = true;
        else if (line == "$EndElements")
          elements = false;
        std::istringstream       tokens(line);
        std::vector<std::string> t;
        for (std::string w; tokens >> w;)
          t.push_back(w);
        if (elements && t.size() > 3 && t[1] == "4" && (n_tets++ % 3 == 0))
          std::swap(t[t.size() - 1], t[t.size() - 2]);
        for (std::size_t k = 0; k < t.size(); ++k)
          out << (k ? " " : "") << t[k];
        out << "\n";
      }
    return write_temp_mesh("inverted", out.str());
  }

  // A copy of the v2 test mesh with every other triangle left out (their
  // faces get deal.II's default boundary id 0) and a node that no element
  // uses, far outside the mesh.
  std::string
  untagged_and_orphan_copy()
  {
    std::ifstream            in(mesh_file("block_physical.msh"));
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
      lines.push_back(line);
    std::vector<std::string> out;
    int                      n_triangles = 0;
    for (std::size_t i = 0; i < lines.size(); ++i)
      {
        if (lines[i] == "$Nodes")
          {
            const int n = std::stoi(lines[i + 1]);
            out.push_back(lines[i]);
            out.push_back(std::to_string(n + 1));
            for (int k = 0; k < n; ++k)
              out.push_back(lines[i + 2 + k]);
            out.push_back(std::to_string(n + 1000) + " 100 -50 70");
            i += 1 + n;
            continue;
          }
        if (lines[i] == "$Elements")
          {
            const int                n = std::stoi(lines[i + 1]);
            std::vector<std::string> kept;
            for (int k = 0; k < n; ++k)
              {
                std::istringstream t(lines[i + 2 + k]);
                int                tag, type;
                t >> tag >> type;
                if (type == 2 && n_triangles++ % 2 == 0)
                  continue;
                kept.push_back(lines[i + 2 + k]);
              }
            out.push_back(lines[i]);
            out.push_back(std::to_string(kept.size()));
            out.insert(out.end(), kept.begin(), kept.end());
            i += 1 + n;
            continue;
          }
        out.push_back(lines[i]);
      }
    std::string text;
    for (const auto &l : out)
      text += l + "\n";
    return write_temp_mesh("untagged", text);
  }

  void
  read_with_grid_in(const std::string &file, Triangulation<3> &tria)
  {
    GridIn<3> grid_in;
    grid_in.attach_triangulation(tria);
    std::ifstream in(file);
    grid_in.read_msh(in);
  }

  // The mesh of `tria` must equal `mesh` entry by entry.
  void
  expect_same_mesh(const Triangulation<3> &tria, const SerialMesh &mesh)
  {
    ASSERT_EQ(tria.n_vertices(), mesh.vertices.size());
    for (unsigned int v = 0; v < mesh.vertices.size(); ++v)
      ASSERT_EQ(tria.get_vertices()[v], mesh.vertices[v]) << "vertex " << v;
    ASSERT_EQ(tria.n_active_cells(), mesh.n_cells());
    for (const auto &cell : tria.active_cell_iterators())
      {
        const auto c = cell->active_cell_index();
        for (unsigned int k = 0; k < 4; ++k)
          ASSERT_EQ(cell->vertex_index(k), mesh.cells[c][k]) << "cell " << c;
        ASSERT_EQ(cell->material_id(), mesh.material_ids[c]);
        for (unsigned int f = 0; f < 4; ++f)
          ASSERT_EQ(cell->face(f)->at_boundary() ?
                      cell->face(f)->boundary_id() :
                      numbers::internal_face_boundary_id,
                    mesh.face_boundary_ids[c][f])
            << "cell " << c << " face " << f;
      }
  }

  void
  expect_same_description(const TriangulationDescription::Description<3, 3> &a,
                          const TriangulationDescription::Description<3, 3> &b)
  {
    ASSERT_EQ(a.coarse_cell_vertices, b.coarse_cell_vertices);
    ASSERT_EQ(a.coarse_cell_index_to_coarse_cell_id,
              b.coarse_cell_index_to_coarse_cell_id);
    ASSERT_EQ(a.coarse_cells.size(), b.coarse_cells.size());
    for (std::size_t c = 0; c < a.coarse_cells.size(); ++c)
      {
        ASSERT_EQ(a.coarse_cells[c].vertices, b.coarse_cells[c].vertices);
        ASSERT_EQ(a.coarse_cells[c].material_id, b.coarse_cells[c].material_id);
        ASSERT_EQ(a.coarse_cells[c].manifold_id, b.coarse_cells[c].manifold_id);
      }
    ASSERT_EQ(a.cell_infos.size(), b.cell_infos.size());
    ASSERT_EQ(a.cell_infos[0].size(), b.cell_infos[0].size());
    for (std::size_t c = 0; c < a.cell_infos[0].size(); ++c)
      {
        const auto &x = a.cell_infos[0][c], &y = b.cell_infos[0][c];
        ASSERT_EQ(x.id, y.id);
        ASSERT_EQ(x.subdomain_id, y.subdomain_id) << "cell " << c;
        ASSERT_EQ(x.manifold_id, y.manifold_id);
        for (unsigned int l = 0; l < 6; ++l) // a tetrahedron's lines
          ASSERT_EQ(x.manifold_line_ids[l], y.manifold_line_ids[l]);
        for (unsigned int f = 0; f < 4; ++f)
          ASSERT_EQ(x.manifold_quad_ids[f], y.manifold_quad_ids[f]);
        ASSERT_EQ(x.boundary_ids, y.boundary_ids) << "cell " << c;
      }
  }

  // Every entry of the mesh on this rank's part, against deal.II's
  // description built from the serial Triangulation partitioned the same way
  void
  check_against_dealii(Triangulation<3> &tria, const SerialMesh &mesh)
  {
    expect_same_mesh(tria, mesh);
    const MPI_Comm     comm    = MPI_COMM_WORLD;
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
    // more parts than ranks too: the partition and each part's ghost layer
    // (deal.II's description for a rank beyond the communicator is built
    // the same way; only this rank's is checked against it)
    for (const unsigned int n_parts : {n_ranks, n_ranks + 2})
      {
        const auto owner = clbc::mesh::partition_cells(mesh, n_parts, "metis");
        GridTools::partition_triangulation(n_parts, tria);
        for (const auto &cell : tria.active_cell_iterators())
          ASSERT_EQ(cell->subdomain_id(), owner[cell->active_cell_index()]);
        if (n_parts != n_ranks)
          continue;
        const auto cells = clbc::mesh::cells_of_parts(mesh, owner, n_parts);
        const auto mine  = clbc::mesh::make_description(
          clbc::mesh::extract_part(mesh, owner, cells[rank]), comm);
        const auto theirs = TriangulationDescription::Utilities::
          create_description_from_triangulation(
            tria, comm, TriangulationDescription::default_setting, rank);
        expect_same_description(mine, theirs);
      }
  }

  // The fully distributed triangulations built both ways agree.
  void
  check_distributed(const std::function<void(Triangulation<3> &)> &make,
                    const std::function<SerialMesh()>             &serial)
  {
    const MPI_Comm                               comm = MPI_COMM_WORLD;
    parallel::fullydistributed::Triangulation<3> theirs(comm);
    clbc::mesh::Triangulation                    mine(comm); // its lookup
    theirs.create_triangulation(
      TriangulationDescription::Utilities::
        create_description_from_triangulation_in_groups<3, 3>(
          make,
          [](Triangulation<3> &t, const MPI_Comm &c, unsigned int) {
            GridTools::partition_triangulation(
              Utilities::MPI::n_mpi_processes(c), t);
          },
          comm,
          Utilities::MPI::n_mpi_processes(comm)));
    SerialMesh mesh;
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      mesh = serial();
    clbc::mesh::distribute(mesh, mine, "metis");
    EXPECT_EQ(mesh.n_cells(), 0u); // emptied
    ASSERT_EQ(mine.n_global_active_cells(), theirs.n_global_active_cells());
    ASSERT_EQ(mine.n_active_cells(), theirs.n_active_cells());
    ASSERT_EQ(mine.n_locally_owned_active_cells(),
              theirs.n_locally_owned_active_cells());
    auto a = mine.begin_active();
    for (auto b = theirs.begin_active(); b != theirs.end(); ++a, ++b)
      {
        ASSERT_EQ(a->id(), b->id());
        // the coarse cell of an id: our buckets as deal.II's search
        ASSERT_EQ(mine.create_cell_iterator(a->id()), a);
        ASSERT_EQ(theirs.create_cell_iterator(b->id())->index(), a->index());
        ASSERT_EQ(a->subdomain_id(), b->subdomain_id());
        ASSERT_EQ(a->material_id(), b->material_id());
        for (unsigned int v = 0; v < 4; ++v)
          ASSERT_EQ(a->vertex(v), b->vertex(v));
        for (unsigned int f = 0; f < 4; ++f)
          {
            ASSERT_EQ(a->face(f)->at_boundary(), b->face(f)->at_boundary());
            ASSERT_EQ(a->face(f)->boundary_id(), b->face(f)->boundary_id());
          }
      }
    // an id that no cell of this rank has is an error, not another cell
    types::coarse_cell_id absent = 0;
    for (const auto &cell : mine.active_cell_iterators())
      if (!cell->is_artificial())
        absent = std::max(absent, cell->id().get_coarse_cell_id() + 1);
    EXPECT_THROW(mine.create_cell_iterator(CellId(absent, {})), ExceptionBase);
  }
} // namespace

TEST(SerialMesh, GmshV2MatchesGridIn)
{
  Triangulation<3> tria;
  read_with_grid_in(mesh_file("block_physical.msh"), tria);
  check_against_dealii(tria,
                       clbc::mesh::read_msh(mesh_file("block_physical.msh")));
}

TEST(SerialMesh, GmshV4MatchesGridIn)
{
  Triangulation<3> tria;
  read_with_grid_in(mesh_file("block_physical_v4.msh"), tria);
  check_against_dealii(
    tria, clbc::mesh::read_msh(mesh_file("block_physical_v4.msh")));
}

TEST(SerialMesh, NegativeCellsTurnedAsGridInDoes)
{
  const std::string file = inverted_copy();
  Triangulation<3>  tria;
  read_with_grid_in(file, tria);
  const auto mesh = clbc::mesh::read_msh(file);
  // the copy really has negative cells, and they are turned back
  const auto in_file =
    clbc::mesh::read_msh_entries(mesh_file("block_physical.msh"));
  const auto plain = clbc::mesh::read_msh(mesh_file("block_physical.msh"));
  ASSERT_EQ(plain.n_cells(), mesh.n_cells());
  unsigned int n_turned = 0;
  for (std::size_t c = 0; c < mesh.n_cells(); ++c)
    {
      n_turned += plain.cells[c] != mesh.cells[c];
      EXPECT_GT(GridTools::cell_measure<3>(
                  mesh.vertices,
                  ArrayView<const unsigned int>(mesh.cells[c].data(), 4)),
                0.);
    }
  EXPECT_EQ(n_turned, 0u);
  const auto swapped = clbc::mesh::read_msh_entries(file);
  std::filesystem::remove(file);
  unsigned int n_swapped = 0;
  for (std::size_t c = 0; c < swapped.tetrahedra.size(); ++c)
    n_swapped += swapped.tetrahedra[c] != in_file.tetrahedra[c];
  EXPECT_EQ(n_swapped, (in_file.tetrahedra.size() + 2) / 3);
  check_against_dealii(tria, mesh);
}

TEST(SerialMesh, UntaggedFacesAndUnusedNode)
{
  const std::string file = untagged_and_orphan_copy();
  Triangulation<3>  tria;
  read_with_grid_in(file, tria);
  auto mesh = clbc::mesh::read_msh(file);
  std::filesystem::remove(file);
  // the copy has boundary faces with id 0 and a vertex no cell uses
  unsigned int n_zero = 0;
  for (const auto &ids : mesh.face_boundary_ids)
    n_zero += std::count(ids.begin(), ids.end(), 0u);
  EXPECT_GT(n_zero, 0u);
  EXPECT_EQ(tria.n_vertices(), mesh.vertices.size());
  check_against_dealii(tria, mesh);
  // the unused node counts neither for the bounding box nor for the ids
  const auto box = GridTools::compute_bounding_box(tria);
  EXPECT_EQ(mesh.bounding_box().first, box.get_boundary_points().first);
  EXPECT_EQ(mesh.bounding_box().second, box.get_boundary_points().second);
  EXPECT_LT(mesh.bounding_box().second[0], 100.);
  auto plain = clbc::mesh::read_msh(mesh_file("block_physical.msh"));
  clbc::mesh::set_bounding_box_boundary_ids(mesh);
  clbc::mesh::set_bounding_box_boundary_ids(plain);
  EXPECT_EQ(mesh.face_boundary_ids, plain.face_boundary_ids);
  const auto info = clbc::mesh::check_cells(mesh, 1e-3, file);
  EXPECT_EQ(info.upper, box.get_boundary_points().second);
}

TEST(SerialMesh, BoxMatchesGridGenerator)
{
  Triangulation<3> tria;
  GridGenerator::subdivided_hyper_rectangle_with_simplices(
    tria, {3, 2, 4}, Point<3>(0, 0, 0), Point<3>(1, 0.5, 2), false);
  auto mesh = clbc::mesh::from_triangulation(tria);
  check_against_dealii(tria, mesh);
}

TEST(SerialMesh, BoundingBoxIds)
{
  // a box of 2 x 3 x 2 hexahedra, 5 tetrahedra each: every hexahedron face
  // on the box's boundary is two triangles, with the id of its box face
  Triangulation<3> tria;
  GridGenerator::subdivided_hyper_rectangle_with_simplices(
    tria, {2, 3, 2}, Point<3>(-1, 0, 0), Point<3>(1, 3, 1), false);
  auto mesh = clbc::mesh::from_triangulation(tria);
  clbc::mesh::set_bounding_box_boundary_ids(mesh);
  const Point<3>          lo(-1, 0, 0), hi(1, 3, 1);
  std::map<unsigned, int> count;
  for (std::size_t c = 0; c < mesh.n_cells(); ++c)
    for (unsigned int f = 0; f < 4; ++f)
      {
        const auto id = mesh.face_boundary_ids[c][f];
        if (id == numbers::internal_face_boundary_id)
          continue;
        ++count[id];
        ASSERT_LT(id, 6u);
        const unsigned int d     = id / 2;
        const double       plane = id % 2 ? hi[d] : lo[d];
        for (const auto v : clbc::mesh::face_vertices(mesh.cells[c], f))
          EXPECT_DOUBLE_EQ(mesh.vertices[v][d], plane);
      }
  EXPECT_EQ(count,
            (std::map<unsigned, int>{
              {0, 12}, {1, 12}, {2, 8}, {3, 8}, {4, 12}, {5, 12}}));
}

TEST(MeshDistribution, SameTriangulationAsDealII)
{
  for (const std::string name : {"block_physical.msh", "block_physical_v4.msh"})
    check_distributed(
      [&](Triangulation<3> &t) { read_with_grid_in(mesh_file(name), t); },
      [&]() { return clbc::mesh::read_msh(mesh_file(name)); });
  const auto box = [](Triangulation<3> &t) {
    GridGenerator::subdivided_hyper_rectangle_with_simplices(
      t, {4, 3, 5}, Point<3>(0, 0, 0), Point<3>(1, 1, 1), false);
  };
  check_distributed(box, [&]() {
    Triangulation<3> t;
    box(t);
    return clbc::mesh::from_triangulation(t);
  });
}

// mesh::Triangulation's lookup of a coarse cell by id on ids that are
// sparse and not in the order of the coarse cells (ours are dense and in
// order): the same cells as deal.II's, and an absent id throws.
TEST(MeshDistribution, CoarseCellLookupOnScatteredIds)
{
  const MPI_Comm comm        = MPI_COMM_WORLD;
  auto           description = TriangulationDescription::Utilities::
    create_description_from_triangulation_in_groups<3, 3>(
      [](Triangulation<3> &t) {
        GridGenerator::subdivided_hyper_rectangle_with_simplices(
          t, {4, 3, 5}, Point<3>(0, 0, 0), Point<3>(1, 1, 1), false);
      },
      [](Triangulation<3> &t, const MPI_Comm &c, unsigned int) {
        GridTools::partition_triangulation(Utilities::MPI::n_mpi_processes(c),
                                           t);
      },
      comm,
      Utilities::MPI::n_mpi_processes(comm));
  // id -> a sparse id in the reverse order
  const auto scatter = [](const types::coarse_cell_id id) {
    return 7 * (1000 - id) + 3;
  };
  for (auto &id : description.coarse_cell_index_to_coarse_cell_id)
    id = scatter(id);
  for (auto &level : description.cell_infos)
    for (auto &info : level)
      {
        const CellId old(info.id);
        info.id =
          CellId(scatter(old.get_coarse_cell_id()), {}).template to_binary<3>();
      }
  ASSERT_FALSE(
    std::is_sorted(description.coarse_cell_index_to_coarse_cell_id.begin(),
                   description.coarse_cell_index_to_coarse_cell_id.end()));
  parallel::fullydistributed::Triangulation<3> theirs(comm);
  clbc::mesh::Triangulation                    mine(comm);
  theirs.create_triangulation(description);
  mine.create_triangulation(description);
  ASSERT_EQ(mine.n_active_cells(), theirs.n_active_cells());
  auto a = mine.begin_active();
  for (auto b = theirs.begin_active(); b != theirs.end(); ++a, ++b)
    {
      ASSERT_EQ(a->id(), b->id());
      ASSERT_EQ(a->subdomain_id(), b->subdomain_id());
      ASSERT_EQ(mine.create_cell_iterator(a->id()), a);
      ASSERT_EQ(theirs.create_cell_iterator(b->id())->index(), a->index());
    }
  // absent: below the rank's ids, in the gaps between them, above them
  EXPECT_THROW(mine.create_cell_iterator(CellId(scatter(1000), {})),
               ExceptionBase);
  EXPECT_THROW(mine.create_cell_iterator(CellId(0, {})), ExceptionBase);
  types::coarse_cell_id largest = 0;
  for (const auto id : description.coarse_cell_index_to_coarse_cell_id)
    {
      largest = std::max(largest, id);
      EXPECT_THROW(mine.create_cell_iterator(CellId(id + 1, {})),
                   ExceptionBase);
    }
  EXPECT_THROW(mine.create_cell_iterator(CellId(largest + 7, {})),
               ExceptionBase);
  EXPECT_THROW(mine.create_cell_iterator(
                 CellId(numbers::invalid_coarse_cell_id, {})),
               ExceptionBase);
}
