// From the serial mesh on rank 0 to the fully distributed triangulation: the
// cells are partitioned (METIS or Zoltan, on the graph of face neighbours, as
// GridTools::partition_triangulation does), each rank is sent its share as
// flat arrays and builds its own TriangulationDescription. No rank, rank 0
// included, builds a deal.II Triangulation of a whole Gmsh mesh (the built-in
// box alone is made by deal.II's GridGenerator on rank 0, then flattened).
#ifndef clbc_mesh_mesh_distribution_h
#define clbc_mesh_mesh_distribution_h

#include <clbc/mesh/serial_mesh.h>

#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/grid/tria_description.h>

#include <mpi.h>
#include <string>
#include <vector>

namespace clbc::mesh
{
  /// One rank's share of the serial mesh: the cells it owns and every cell
  /// that shares a vertex with one of them (its ghost layer), in the serial
  /// order, on the vertices they use (also in the serial order).
  struct MeshPart
  {
    std::vector<dealii::Point<3>>                          vertices;
    std::vector<std::array<unsigned int, 4>>               cells; // local
    std::vector<dealii::types::material_id>                material_ids;
    std::vector<std::array<dealii::types::boundary_id, 4>> face_boundary_ids;
    std::vector<dealii::types::coarse_cell_id> global_ids; // serial index
    std::vector<dealii::types::subdomain_id>   owners;
  };

  /// The owner rank of each cell: METIS ("metis") or Zoltan ("zoltan") on
  /// the face-neighbour graph, exactly as GridTools::partition_triangulation
  /// on the Triangulation of the same cells.
  std::vector<unsigned int>
  partition_cells(const SerialMesh  &mesh,
                  unsigned int       n_parts,
                  const std::string &partitioner);

  /// For each part, the cells it holds (owned and ghost), sorted.
  std::vector<std::vector<unsigned int>>
  cells_of_parts(const SerialMesh                &mesh,
                 const std::vector<unsigned int> &owner,
                 unsigned int                     n_parts);

  MeshPart
  extract_part(const SerialMesh                &mesh,
               const std::vector<unsigned int> &owner,
               const std::vector<unsigned int> &cells);

  /// The description deal.II's create_description_from_triangulation would
  /// give for the part's rank (tested against it), but for the level
  /// subdomain ids: artificial (there are no multigrid levels).
  dealii::TriangulationDescription::Description<3, 3>
  make_description(const MeshPart &part, MPI_Comm comm);

  /// Collective. Partitions `serial`, which only rank 0 holds, sends each
  /// rank its part and builds `tria`. `serial` is emptied on rank 0.
  void
  distribute(SerialMesh                                           &serial,
             dealii::parallel::fullydistributed::Triangulation<3> &tria,
             const std::string                                    &partitioner);
} // namespace clbc::mesh

#endif
