// The mesh of unit cells: built-in box or Gmsh file, boundary ids, cell
// checks (the distribution over the ranks: mesh_distribution.h).
#ifndef clbc_mesh_mesh_builder_h
#define clbc_mesh_mesh_builder_h

#include <clbc/mesh/mesh_parameters.h>
#include <clbc/mesh/serial_mesh.h>

#include <deal.II/base/point.h>

#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>
#include <ostream>

namespace clbc::mesh
{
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
    unsigned int              n_parts = 0;  // of a split mesh (else 0)
    std::vector<unsigned int> material_ids; // distinct, sorted

    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &n_cells &n_vertices &total_volume &min_volume &max_volume
        &min_shape_quality &lower &upper &source &n_parts &material_ids;
    }
  };

  /// Builds the whole (serial) mesh on the calling rank alone: the built-in
  /// box, or a Gmsh file (a .geo file is meshed through the Gmsh API into
  /// `scratch_directory`). Throws std::runtime_error naming the file and
  /// what is wrong.
  SerialMesh
  make_serial_mesh(const MeshParameters &prm,
                   const std::string    &scratch_directory);

  /// Refuses cells that are not tetrahedra (by name), inverted cells (volume
  /// of the other sign than the majority) and degenerate cells: shape quality
  /// q = 6 sqrt(2) |V| / l_rms^3 below `tolerance` (l_rms the root mean square
  /// of the six edge lengths; q = 1 for the regular tetrahedron, towards 0
  /// for slivers, needles and flat cells, whatever the cell's size), or a
  /// volume that is not finite; with their count, the worst q and the
  /// location of the first.
  MeshInfo
  check_cells(const SerialMesh  &mesh,
              double             tolerance,
              const std::string &source);

} // namespace clbc::mesh

#endif
