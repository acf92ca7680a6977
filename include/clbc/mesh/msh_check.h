// A validating pre-parser for Gmsh .msh files: deal.II's GridIn::read_msh
// asserts, crashes, hangs or allocates without bound on some damaged files, so
// a file reaches it only after this check. Free of deal.II.
#ifndef clbc_mesh_msh_check_h
#define clbc_mesh_msh_check_h

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace clbc::mesh
{
  /// What a checked msh file holds.
  struct MshContents
  {
    std::string version; // as in the file: "2.2", "4.1", ...
    std::size_t n_nodes      = 0;
    std::size_t n_tetrahedra = 0;
    std::size_t n_triangles  = 0;
    std::size_t n_other      = 0; // lines and points
    /// a part of a mesh split by Gmsh (gmsh -part N -part_split): the
    /// number of parts N and the part this file holds (1 to N); 0 and 0
    /// for a whole mesh
    unsigned int n_partitions = 0;
    unsigned int partition    = 0;
  };

  /// The entries of a checked msh file as deal.II's GridIn::read_msh takes
  /// them (filled by check_msh on request).
  struct MshEntries
  {
    /// the nodes in file order: GridIn's vertex i is node i
    std::vector<int>                   node_tags;
    std::vector<std::array<double, 3>> coordinates;
    /// the tetrahedra in file order, by node tag in the file's order, and
    /// their physical tag (GridIn's material id; 0 without one)
    std::vector<std::array<int, 4>> tetrahedra;
    std::vector<int>                tetrahedron_physical;
    /// their element tags
    std::vector<long long> tetrahedron_tags;
    /// the triangles (boundary faces), node tags sorted, duplicates removed,
    /// with their physical tag (GridIn's boundary id)
    std::vector<std::array<int, 3>> triangles;
    std::vector<int>                triangle_physical;
  };

  /// Checks the text of an ASCII Gmsh file, format 2 (2.0, 2.1, 2.2) or 4
  /// (4.0, 4.1), as deal.II's GridIn::read_msh reads it, and throws
  /// std::runtime_error naming `name` and the line (where there is one) at the
  /// first problem:
  /// - the sections $MeshFormat, [$PhysicalNames], [$Entities (4.1)], $Nodes,
  ///   $Elements in this order, each closed by its $End marker ($Comments and
  ///   the like before $Nodes are refused: deal.II cannot skip them); after
  ///   $EndElements only complete sections ($Name ... $EndName);
  /// - every count (of entities, node and element blocks, nodes, elements)
  ///   plausible against the size of the file before anything is read, and
  ///   equal to the entries actually present;
  /// - every number parses entirely ("12a" is an error); coordinates finite;
  /// - format 4 entity blocks: dimension 0 to 3, a declared entity, parametric
  ///   flag 0 (parametric coordinates are refused: deal.II misreads them),
  ///   tags within the header's bounds (4.1); partitioned meshes refused
  ///   unless `part` (then a file of gmsh -part N -part_split: format 4.1,
  ///   $PartitionedEntities with N and no ghost entities, the tetrahedra of
  ///   one part; the triangles of the partition boundaries, which Gmsh adds
  ///   to the part, are left out);
  /// - element types that deal.II reads and clbc uses: points, lines,
  ///   triangles, tetrahedra (other volume cells, quadrangles and higher-order
  ///   elements are refused by name), each with its number of nodes, in an
  ///   entity block of its dimension;
  /// - node tags unique; elements refer to existing, distinct nodes;
  /// - at most one physical tag per entity (format 4), none negative;
  /// - topology deal.II cannot represent: two tetrahedra with the same nodes,
  ///   a face shared by more than two tetrahedra, a triangle that is not a
  ///   boundary face of the tetrahedra (deal.II reads triangles as boundary
  ///   faces), the same triangle with two physical tags;
  /// - at least one tetrahedron.
  /// Binary files are refused by name. Memory is proportional to the entries
  /// present, never to a count read from the file.
  /// With `entries`, also fills it.
  MshContents
  check_msh(std::string_view   text,
            const std::string &name,
            MshEntries        *entries = nullptr,
            bool               part    = false);

  /// Reads the whole of `file`, checks it with check_msh and returns its
  /// entries; the text is freed before the return. With `contents`, also
  /// what check_msh reports; with `part`, the file may be one part of a mesh
  /// split by Gmsh.
  MshEntries
  read_msh_entries(const std::string &file,
                   MshContents       *contents = nullptr,
                   bool               part     = false);
} // namespace clbc::mesh

#endif
