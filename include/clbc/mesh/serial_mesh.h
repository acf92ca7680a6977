// The whole mesh as flat arrays, held by rank 0 alone between reading and
// distribution: about 40 bytes per cell, where a serial deal.II
// Triangulation takes about 300 (and twice that while it is built).
#ifndef clbc_mesh_serial_mesh_h
#define clbc_mesh_serial_mesh_h

#include <deal.II/base/point.h>
#include <deal.II/base/types.h>
#include <deal.II/grid/tria.h>

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace clbc::mesh
{
  /// Tetrahedra on vertices, in the order and with the vertex order, material
  /// ids and boundary ids that a deal.II Triangulation read from the same
  /// source would have.
  struct SerialMesh
  {
    std::vector<dealii::Point<3>>            vertices;
    std::vector<std::array<unsigned int, 4>> cells; // vertex indices
    std::vector<dealii::types::material_id>  material_ids;
    /// per cell and face (deal.II's face numbering of the tetrahedron): the
    /// boundary id of a boundary face, numbers::internal_face_boundary_id
    /// for an interior one
    std::vector<std::array<dealii::types::boundary_id, 4>> face_boundary_ids;

    std::size_t
    n_cells() const
    {
      return cells.size();
    }

    /// Frees everything.
    void
    clear();

    /// The bounding box {lower, upper} of the cells' vertices (a node no cell
    /// uses does not count, as in GridTools::compute_bounding_box).
    std::pair<dealii::Point<3>, dealii::Point<3>>
    bounding_box() const;
  };

  /// The vertices of face f of a tetrahedron in deal.II's numbering.
  std::array<unsigned int, 3>
  face_vertices(const std::array<unsigned int, 4> &cell, unsigned int f);

  /// The neighbour of each cell across each face (numbers::invalid_unsigned_int
  /// on the boundary), from one sort of the 4 x n_cells faces. Throws if a
  /// face has more than two cells (the msh check refuses such files first).
  std::vector<std::array<unsigned int, 4>>
  face_neighbours(const std::vector<std::array<unsigned int, 4>> &cells);

  /// Reads an ASCII Gmsh file as deal.II's GridIn::read_msh would (vertex
  /// and cell order, material ids from the tetrahedra's physical tags,
  /// boundary ids from the triangles', 0 on other boundary faces, negative
  /// cells turned by swapping their last two vertices), after check_msh:
  /// a damaged file is refused with a message naming it and the line.
  SerialMesh
  read_msh(const std::string &file);

  /// The mesh of a (serial) Triangulation of level-0 active cells.
  SerialMesh
  from_triangulation(const dealii::Triangulation<3> &tria);

  /// Boundary ids of the bounding-box faces: 0 x-min, 1 x-max, 2 y-min, 3
  /// y-max, 4 z-min, 5 z-max; any other boundary face gets 6.
  void
  set_bounding_box_boundary_ids(SerialMesh &mesh);

  /// The same for the box from `lo` to `hi` (of a whole mesh of which `mesh`
  /// is a part).
  void
  set_bounding_box_boundary_ids(SerialMesh             &mesh,
                                const dealii::Point<3> &lo,
                                const dealii::Point<3> &hi);
} // namespace clbc::mesh

#endif
