// A mesh split by Gmsh, read part by part, against the whole file read by
// rank 0 and distributed with Gmsh's partition as the owners: the same
// vertices, cells, material and boundary ids, owners and ghost layer (the
// global ids are the Gmsh element tags), and the same statistics of the
// whole mesh; damaged or mismatched splits refused alike on every rank. Run
// on 1 and on 2 ranks, with the block split into 3 parts and into 2.
#include <clbc/mesh/mesh_builder.h>
#include <clbc/mesh/mesh_distribution.h>
#include <clbc/mesh/mesh_parts.h>
#include <clbc/mesh/msh_check.h>
#include <clbc/mesh/serial_mesh.h>
#include <clbc/utilities/agreed_error.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

using namespace dealii;

namespace
{
  const std::string meshes = std::string(CLBC_SOURCE_DIR) + "/tests/app/meshes/";

  // The part the whole-file path gives this rank, with Gmsh's partition of
  // `pattern` (read from its files) as the owners.
  clbc::mesh::MeshPart
  expected_part(const std::string      &whole,
                const std::string      &pattern,
                const bool              bounding_box,
                std::vector<long long> &tags_of_serial)
  {
    const MPI_Comm     comm    = MPI_COMM_WORLD;
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    const unsigned int n_parts =
      clbc::mesh::part_count(clbc::mesh::part_file(pattern, 1));
    std::map<long long, unsigned int> rank_of_tag;
    for (unsigned int k = 1; k <= n_parts; ++k)
      {
        clbc::mesh::MshContents c;
        const auto              e = clbc::mesh::read_msh_entries(
          clbc::mesh::part_file(pattern, k), &c, true);
        EXPECT_EQ(c.n_partitions, n_parts);
        EXPECT_EQ(c.partition, k);
        unsigned int r = 0;
        while (clbc::mesh::parts_of_rank(r, n_ranks, n_parts).second < k)
          ++r;
        for (const long long t : e.tetrahedron_tags)
          rank_of_tag[t] = r;
      }
    tags_of_serial = clbc::mesh::read_msh_entries(whole).tetrahedron_tags;
    auto serial = clbc::mesh::read_msh(whole);
    if (bounding_box)
      clbc::mesh::set_bounding_box_boundary_ids(serial);
    std::vector<unsigned int> owner;
    for (const long long t : tags_of_serial)
      owner.push_back(rank_of_tag.at(t));
    EXPECT_EQ(rank_of_tag.size(), serial.n_cells());
    const auto cells = clbc::mesh::cells_of_parts(serial, owner, n_ranks);
    return clbc::mesh::extract_part(
      serial, owner, cells[Utilities::MPI::this_mpi_process(comm)]);
  }

  void
  expect_same_as_whole(const std::string &pattern,
                       const bool         bounding_box = false)
  {
    const std::string      whole = meshes + "block_physical_v4.msh";
    std::vector<long long> tags;
    const auto expected = expected_part(whole, pattern, bounding_box, tags);
    clbc::mesh::MeshInfo info;
    const auto           part = clbc::mesh::read_mesh_part(
      pattern, 1e-3, bounding_box, MPI_COMM_WORLD, info);

    ASSERT_EQ(part.vertices.size(), expected.vertices.size());
    for (std::size_t v = 0; v < part.vertices.size(); ++v)
      ASSERT_EQ(part.vertices[v], expected.vertices[v]) << v;
    ASSERT_EQ(part.cells.size(), expected.cells.size());
    for (std::size_t c = 0; c < part.cells.size(); ++c)
      {
        EXPECT_EQ(part.cells[c], expected.cells[c]) << c;
        EXPECT_EQ(part.material_ids[c], expected.material_ids[c]);
        EXPECT_EQ(part.face_boundary_ids[c], expected.face_boundary_ids[c]);
        EXPECT_EQ(part.owners[c], expected.owners[c]);
        EXPECT_EQ(part.global_ids[c],
                  static_cast<types::coarse_cell_id>(
                    tags[expected.global_ids[c]]));
      }
    // boundary ids 11, 12, 13 and material 7 from the physical groups (or
    // 0 to 5 from the bounding box): the test is not empty
    std::size_t n_tagged = 0;
    for (const auto &f : part.face_boundary_ids)
      for (const auto id : f)
        n_tagged += bounding_box ? id < 6 : id == 11 || id == 12 || id == 13;
    EXPECT_GT(n_tagged, 0u);

    const auto whole_info = clbc::mesh::check_cells(
      clbc::mesh::read_msh(whole), 1e-3, whole);
    EXPECT_EQ(info.n_cells, whole_info.n_cells);
    EXPECT_EQ(info.n_vertices, whole_info.n_vertices);
    EXPECT_NEAR(info.total_volume, whole_info.total_volume, 1e-12);
    EXPECT_EQ(info.min_volume, whole_info.min_volume);
    EXPECT_EQ(info.max_volume, whole_info.max_volume);
    EXPECT_EQ(info.min_shape_quality, whole_info.min_shape_quality);
    EXPECT_EQ(info.lower, whole_info.lower);
    EXPECT_EQ(info.upper, whole_info.upper);
    EXPECT_EQ(info.material_ids, whole_info.material_ids);
    EXPECT_EQ(info.source, pattern);
    EXPECT_EQ(info.n_parts,
              clbc::mesh::part_count(clbc::mesh::part_file(pattern, 1)));
  }

  // A split of copies: part k of the set is the file `files[k - 1]`.
  std::string
  split_of(const std::string &name, const std::vector<std::string> &files)
  {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("clbc_parts_" + name + "_" +
                      std::to_string(
                        Utilities::MPI::this_mpi_process(MPI_COMM_WORLD)));
    std::filesystem::create_directories(dir);
    const std::string pattern = (dir / "m_*.msh").string();
    for (std::size_t k = 0; k < files.size(); ++k)
      std::filesystem::copy_file(
        files[k],
        clbc::mesh::part_file(pattern, k + 1),
        std::filesystem::copy_options::overwrite_existing);
    return pattern;
  }

  // Every rank throws the agreed error, and its message holds `what`.
  void
  expect_refused(const std::string &pattern, const std::string &what)
  {
    clbc::mesh::MeshInfo info;
    try
      {
        clbc::mesh::read_mesh_part(pattern, 1e-3, false, MPI_COMM_WORLD, info);
        ADD_FAILURE() << "no error for " << pattern;
      }
    catch (const std::exception &e)
      {
        EXPECT_NE(dynamic_cast<const clbc::AgreedError *>(&e), nullptr);
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos)
          << e.what();
      }
  }
} // namespace

TEST(MeshParts, PatternAndFiles)
{
  EXPECT_TRUE(clbc::mesh::is_part_pattern("a/b/cube_*.msh"));
  EXPECT_FALSE(clbc::mesh::is_part_pattern("a*/cube.msh"));
  EXPECT_EQ(clbc::mesh::part_file("a/cube_*.msh", 12), "a/cube_12.msh");
  EXPECT_EQ(clbc::mesh::part_count(meshes + "block_physical_part_2.msh"), 3u);
  EXPECT_THROW(clbc::mesh::part_count(meshes + "block_physical_v4.msh"),
               std::runtime_error);
  // consecutive parts, every part once, at least one per rank
  for (unsigned int ranks = 1; ranks <= 5; ++ranks)
    for (unsigned int parts = ranks; parts <= 12; ++parts)
      {
        unsigned int next = 0;
        for (unsigned int r = 0; r < ranks; ++r)
          {
            const auto [first, last] =
              clbc::mesh::parts_of_rank(r, ranks, parts);
            EXPECT_EQ(first, next);
            EXPECT_GT(last, first);
            next = last;
          }
        EXPECT_EQ(next, parts);
      }
}

TEST(MeshParts, ThreePartsAsTheWholeMesh)
{
  expect_same_as_whole(meshes + "block_physical_part_*.msh");
}

TEST(MeshParts, TwoPartsAsTheWholeMesh)
{
  expect_same_as_whole(meshes + "block_physical_half_*.msh");
}

TEST(MeshParts, BoundingBoxIdsAsTheWholeMesh)
{
  // Mesh/Boundary ids = bounding box: the box of the whole mesh, not of a
  // rank's part
  expect_same_as_whole(meshes + "block_physical_part_*.msh", true);
}

TEST(MeshParts, MismatchedSplitsAreRefused)
{
  // part 2 of another split
  expect_refused(split_of("mixed",
                          {meshes + "block_physical_half_1.msh",
                           meshes + "block_physical_part_2.msh"}),
                 "the files come from different splits");
  // a part missing: 3 parts announced, 2 files
  expect_refused(split_of("missing",
                          {meshes + "block_physical_part_1.msh",
                           meshes + "block_physical_part_2.msh"}),
                 "cannot open mesh file");
  // a whole mesh where a part belongs
  expect_refused(split_of("whole", {meshes + "block_physical_v4.msh"}),
                 "is not a part of a mesh split by Gmsh");
}

TEST(MeshParts, APartFileIsNoWholeMesh)
{
  // read as a whole mesh, a part is refused with the way to read it
  try
    {
      clbc::mesh::read_msh(meshes + "block_physical_part_1.msh");
      ADD_FAILURE() << "a part read as a whole mesh";
    }
  catch (const std::runtime_error &e)
    {
      EXPECT_NE(std::string(e.what()).find("-part_split"), std::string::npos)
        << e.what();
    }
}
