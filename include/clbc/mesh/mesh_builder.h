// The mesh of unit cells: built-in box or Gmsh file, boundary ids, cell checks,
// and distribution over MPI ranks.
#ifndef clbc_mesh_mesh_builder_h
#define clbc_mesh_mesh_builder_h

#include <clbc/mesh/mesh_parameters.h>

#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/grid/tria.h>

#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>
#include <ostream>

namespace clbc::mesh
{
  using dealii::Triangulation;

  /// Statistics of a checked mesh.
  struct MeshInfo
  {
    unsigned int              n_cells           = 0;
    unsigned int              n_vertices        = 0;
    double                    total_volume      = 0.;
    double                    min_volume        = 0.;
    double                    max_volume        = 0.;
    double                    min_shape_quality = 0.; // see check_cells
    dealii::Point<3>          lower, upper;           // bounding box
    std::string               source;       // file name or "built-in box"
    std::vector<unsigned int> material_ids; // distinct, sorted

    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &n_cells &n_vertices &total_volume &min_volume &max_volume
        &min_shape_quality &lower &upper &source &material_ids;
    }
  };

  /// Builds the whole (serial) mesh on the calling rank alone; a .geo file is
  /// meshed through the Gmsh API into `scratch_directory`. Throws
  /// std::runtime_error naming the file and what is wrong.
  void
  make_serial_mesh(const MeshParameters &prm,
                   Triangulation<3>         &tria,
                   const std::string        &scratch_directory);

  /// Boundary ids of the bounding-box faces: 0 x-min, 1 x-max, 2 y-min, 3
  /// y-max, 4 z-min, 5 z-max; any other boundary face gets 6.
  void
  set_bounding_box_boundary_ids(Triangulation<3> &tria);

  /// Refuses cells that are not tetrahedra (by name), inverted cells (volume
  /// of the other sign than the majority) and degenerate cells: shape quality
  /// q = 6 sqrt(2) |V| / l_rms^3 below `tolerance` (l_rms the root mean square
  /// of the six edge lengths; q = 1 for the regular tetrahedron, towards 0
  /// for slivers, needles and flat cells, whatever the cell's size), or a
  /// volume that is not finite; with their count, the worst q and the
  /// location of the first.
  MeshInfo
  check_cells(const Triangulation<3> &tria,
              double                  tolerance,
              const std::string      &source);

  /// Partitions the serial mesh (METIS or Zoltan), which only rank 0 holds,
  /// and builds the fully distributed triangulation from it: the other ranks
  /// never hold the whole mesh. `serial` is emptied.
  void
  distribute(Triangulation<3>                                     &serial,
             dealii::parallel::fullydistributed::Triangulation<3> &tria,
             const std::string                                    &partitioner);
} // namespace clbc::mesh

#endif
