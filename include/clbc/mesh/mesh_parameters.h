// The "Mesh" subsection: where the unit cells come from, how they are checked
// and distributed, and the named node sets (boxes) loads refer to.
#ifndef clbc_mesh_mesh_parameters_h
#define clbc_mesh_mesh_parameters_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace clbc::mesh
{
  /// The mesh vertices inside a box (bounds inclusive, widened by a small
  /// tolerance of the mesh size).
  struct NodeSetBox
  {
    std::string      name;
    dealii::Point<3> lower, upper;
  };

  struct MeshParameters
  {
    std::string               input_file; // empty: built-in box
    std::string               input_file_resolved;
    dealii::Point<3>          box_lower, box_upper;
    std::vector<unsigned int> box_subdivisions;
    double                    characteristic_length;
    /// .geo variables (name, value) defined before the file is included
    std::vector<std::pair<std::string, double>> geometry_parameters;
    bool                                        boundary_ids_from_bounding_box;
    double                                      degenerate_tolerance;
    std::string                                 partitioner;
    /// "space-filling curve", "Cuthill-McKee" or "none"
    std::string             node_ordering;
    std::vector<NodeSetBox> node_sets;

    /// The edges (m) of the built-in box's hexahedra; empty for a mesh
    /// from a file.
    std::optional<std::array<double, 3>>
    box_hexahedron() const;

    /// The node set called `name`, or nullptr.
    const NodeSetBox *
    node_set(const std::string &name) const;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm,
                     const std::string        &prm_directory);
  };
  /// Whether `file` names the parts of a mesh split by Gmsh: a '*' in its
  /// file name, which stands for the part number 1, 2, ..., N.
  bool
  is_part_pattern(const std::string &file);

  /// The file of part k (1 to N): the last '*' of `pattern` replaced by k.
  std::string
  part_file(const std::string &pattern, unsigned int k);
} // namespace clbc::mesh

#endif
