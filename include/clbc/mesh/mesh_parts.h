// A mesh that Gmsh has split into one file per part (gmsh -part N
// -part_split: NAME_1.msh ... NAME_N.msh), read part by part: each rank reads
// its own parts and no rank ever holds the whole mesh. The ranks find their
// ghost layers (the cells of other parts that share a vertex with theirs)
// by exchanging node tags, so Gmsh's own ghost cells are not needed (the
// file names: is_part_pattern and part_file in mesh_parameters.h).
#ifndef clbc_mesh_mesh_parts_h
#define clbc_mesh_mesh_parts_h

#include <clbc/mesh/mesh_builder.h>
#include <clbc/mesh/mesh_distribution.h>
#include <clbc/mesh/mesh_parameters.h>

#include <deal.II/distributed/fully_distributed_tria.h>

#include <mpi.h>
#include <string>
#include <vector>

namespace clbc::mesh
{
  /// The number of parts N of the part file `file` (its
  /// $PartitionedEntities); throws naming the file if it is not a part file.
  unsigned int
  part_count(const std::string &file);

  /// Which parts (0-based) rank `rank` of `n_ranks` reads of `n_parts`:
  /// [first, last), consecutive, at least one each when n_parts >= n_ranks.
  std::pair<unsigned int, unsigned int>
  parts_of_rank(unsigned int rank, unsigned int n_ranks, unsigned int n_parts);

  /// Collective. Reads this rank's parts of the mesh `pattern` and finds its
  /// ghost layer: the MeshPart the whole-file path (read_msh, then
  /// distribute with Gmsh's partition as the owners) would make, but that
  /// the cells' global ids are their Gmsh element tags. Fills `info` with
  /// the statistics of the whole mesh (the same on every rank). Every
  /// problem (a missing or damaged part, parts of another split, fewer
  /// parts than ranks, a degenerate cell) throws Agreed<std::runtime_error>
  /// on every rank, naming the file.
  MeshPart
  read_mesh_part(const std::string &pattern,
                 double             degenerate_tolerance,
                 bool               boundary_ids_from_bounding_box,
                 MPI_Comm           comm,
                 MeshInfo          &info);

  /// Collective: read_mesh_part, then `tria` from the part. Returns the
  /// number of parts.
  unsigned int
  read_parts(const MeshParameters                                 &prm,
             dealii::parallel::fullydistributed::Triangulation<3> &tria,
             MeshInfo                                             &info);
} // namespace clbc::mesh

#endif
