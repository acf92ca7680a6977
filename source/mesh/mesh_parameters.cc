#include <clbc/io/parameter_parsing.h>
#include <clbc/mesh/mesh_parameters.h>

#include <deal.II/base/utilities.h>

#include <cctype>
#include <filesystem>

namespace clbc::mesh
{
  using namespace dealii::Patterns;
  using dealii::ParameterHandler;

  std::optional<std::array<double, 3>>
  MeshParameters::box_hexahedron() const
  {
    if (!input_file.empty())
      return std::nullopt;
    std::array<double, 3> h;
    for (unsigned int d = 0; d < 3; ++d)
      h[d] = (box_upper[d] - box_lower[d]) / box_subdivisions[d];
    return h;
  }

  const NodeSetBox *
  MeshParameters::node_set(const std::string &name) const
  {
    for (const auto &s : node_sets)
      if (s.name == name)
        return &s;
    return nullptr;
  }

  void
  MeshParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Mesh");
    prm.declare_entry(
      "Input file",
      "",
      Anything(),
      "Mesh of tetrahedral unit cells: a Gmsh mesh (.msh, ASCII format 2 or 4, "
      "physical groups become boundary ids on faces and material ids on cells) "
      "or a Gmsh geometry (.geo, meshed here through the Gmsh API at "
      "'Characteristic length'). A relative path is relative to the directory "
      "of the .prm file. Empty: the built-in box below. A * in the file name "
      "reads a mesh that Gmsh has split into one file per part (gmsh MESH.msh "
      "-0 -part N -part_split -format msh41 -o NAME.msh gives NAME_1.msh ... "
      "NAME_N.msh; set NAME_*.msh): each rank reads its own parts (N >= the "
      "number of ranks, consecutive parts per rank), so no rank holds the "
      "whole mesh; Gmsh's partition replaces 'Partitioner'. Use it for meshes "
      "of millions of cells (a whole file is read and partitioned by rank 0 "
      "alone).");
    prm.declare_entry("Box lower corner",
                      "0, 0, 0",
                      List(Double(), 3, 3),
                      "Built-in box: lower corner x, y, z (m).");
    prm.declare_entry(
      "Box upper corner",
      "1, 1, 1",
      List(Double(), 3, 3),
      "Built-in box: upper corner x, y, z (m); each coordinate larger than the "
      "lower corner's.");
    prm.declare_entry(
      "Box subdivisions",
      "4, 4, 4",
      List(Integer(1), 3, 3),
      "Built-in box: hexahedra along x, y, z, each split into 5 tetrahedra. "
      "Boundary ids: 0 x-min, 1 x-max, 2 y-min, 3 y-max, 4 z-min, 5 z-max.");
    prm.declare_entry(
      "Characteristic length",
      "0.1",
      Double(0.),
      "Target edge length for meshing a .geo file (m), > 0: Gmsh's "
      "Mesh.CharacteristicLengthMin and Max, and the .geo variable "
      "'characteristic_length' (a graded .geo uses it as its finest size and "
      "overrides Min and Max itself).");
    prm.declare_entry(
      "Geometry parameters",
      "",
      Anything(),
      "Variables of a .geo file, defined before it is read: a semicolon-"
      "separated list of 'name = value' (SI units), e.g. 'gamma = 0.5; "
      "notch_width = 0.5e-3'. Empty: the file's defaults.");
    prm.declare_entry(
      "Boundary ids",
      "from file",
      Selection("from file|bounding box"),
      "Where boundary ids of a mesh file come from: its physical surfaces "
      "('from file'), or the faces of its bounding box with the built-in "
      "box's numbering ('bounding box'; other boundary faces get id 6).");
    prm.declare_entry(
      "Degenerate cell tolerance",
      "1e-3",
      Double(0., 1.),
      "Cells whose shape quality q = 6 sqrt(2) |V| / l_rms^3 (1 for the "
      "regular tetrahedron, 0 for a flat one; l_rms the root-mean-square edge "
      "length) is below this value, and inverted cells, are refused "
      "(dimensionless, 0 to 1). Scale-free: graded meshes pass.");
    prm.declare_entry(
      "Partitioner",
      "metis",
      Selection("metis|zoltan"),
      "Graph partitioner distributing the cells over MPI ranks.");
    prm.declare_entry(
      "Node ordering",
      "space-filling curve",
      Selection("space-filling curve|Cuthill-McKee|none"),
      "Order of the particles (the locally owned degrees of freedom) and with "
      "them of the cells in the lattice arrays: 'space-filling curve' (a "
      "Morton curve through the positions: neighbours in space are "
      "neighbours in memory, the fastest force loop), 'Cuthill-McKee' (least "
      "matrix bandwidth) or 'none' (deal.II's order). Results agree to "
      "round-off between orderings.");
    prm.declare_entry(
      "Renumber Cuthill-McKee",
      "true",
      Bool(),
      "Kept for older parameter files: false means Node ordering = none "
      "whatever Node ordering says; true leaves Node ordering in charge.");
    prm.declare_entry(
      "Node sets",
      "",
      Anything(),
      "Named sets of mesh vertices that loads refer to: a semicolon-separated "
      "list of 'name: x0, y0, z0, x1, y1, z1', the vertices in the box from "
      "lower corner (x0, y0, z0) to upper corner (x1, y1, z1) (m), bounds "
      "inclusive within 1e-6 of the mesh size. A flat box (x0 = x1) selects a "
      "plane. Names: letters, digits and '_'. Each set must select a vertex.");
    prm.leave_subsection();
  }

  void
  MeshParameters::parse_parameters(ParameterHandler  &prm,
                                   const std::string &prm_directory)
  {
    using io::reject;
    prm.enter_subsection("Mesh");
    input_file = prm.get("Input file");
    input_file_resolved.clear();
    if (!input_file.empty())
      {
        std::filesystem::path p(input_file);
        if (p.is_relative() && !prm_directory.empty())
          p = std::filesystem::path(prm_directory) / p;
        input_file_resolved   = p.string();
        const std::string ext = p.extension().string();
        if (ext != ".msh" && ext != ".geo")
          reject(
            "Mesh/Input file",
            input_file,
            "the file must end in .msh (Gmsh mesh) or .geo (Gmsh geometry)");
        if (is_part_pattern(p.string()))
          {
            if (ext != ".msh")
              reject("Mesh/Input file",
                     input_file,
                     "a split mesh (a * in the name) is a set of .msh files");
            const std::string first = part_file(p.string(), 1);
            if (!std::filesystem::is_regular_file(first))
              reject("Mesh/Input file",
                     input_file,
                     "no such file: " + first +
                       " (the first part of a mesh split by gmsh -part N "
                       "-part_split)");
          }
        else if (!std::filesystem::is_regular_file(p))
          reject("Mesh/Input file", input_file, "no such file: " + p.string());
      }
    box_lower =
      io::parse_point(prm.get("Box lower corner"), "Mesh/Box lower corner");
    box_upper =
      io::parse_point(prm.get("Box upper corner"), "Mesh/Box upper corner");
    for (unsigned int d = 0; d < 3; ++d)
      if (!(box_upper[d] > box_lower[d]))
        reject("Mesh/Box upper corner",
               prm.get("Box upper corner"),
               "each coordinate must exceed the lower corner's");
    box_subdivisions.clear();
    for (const auto &s :
         dealii::Utilities::split_string_list(prm.get("Box subdivisions")))
      box_subdivisions.push_back(std::stoul(s));
    characteristic_length = prm.get_double("Characteristic length");
    if (!(characteristic_length > 0.))
      reject("Mesh/Characteristic length",
             prm.get("Characteristic length"),
             "must be > 0 (m)");
    geometry_parameters.clear();
    for (const auto &item :
         dealii::Utilities::split_string_list(prm.get("Geometry parameters"),
                                              ';'))
      {
        if (item.empty())
          continue;
        const auto        eq = item.find('=');
        const std::string name =
          dealii::Utilities::trim(item.substr(0, std::min(eq, item.size())));
        bool valid = eq != std::string::npos && !name.empty() &&
                     !std::isdigit(static_cast<unsigned char>(name[0]));
        for (const char c : name)
          valid =
            valid && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
        if (!valid)
          reject("Mesh/Geometry parameters",
                 item,
                 "expected 'name = value' with a .geo variable name (letters, "
                 "digits, '_'), e.g. 'gamma = 0.5'");
        geometry_parameters.emplace_back(
          name,
          io::parse_number(item.substr(eq + 1),
                           "Mesh/Geometry parameters",
                           item));
      }
    boundary_ids_from_bounding_box = prm.get("Boundary ids") == "bounding box";
    degenerate_tolerance = prm.get_double("Degenerate cell tolerance");
    partitioner          = prm.get("Partitioner");
    node_ordering        = prm.get_bool("Renumber Cuthill-McKee") ?
                             prm.get("Node ordering") :
                             "none";
    node_sets.clear();
    for (const auto &f :
         io::split_items(prm.get("Node sets"),
                         2,
                         "Mesh/Node sets",
                         "load_patch: 0.11, 0.0762, 0, 0.12, 0.0762, 0.0254"))
      {
        bool valid = true;
        for (const char c : f[0])
          valid =
            valid && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
        if (!valid || std::isdigit(static_cast<unsigned char>(f[0][0])))
          reject("Mesh/Node sets",
                 f[0],
                 "a node set name is letters, digits and '_', not starting "
                 "with a digit (a number means a boundary id)");
        if (node_set(f[0]) != nullptr)
          reject("Mesh/Node sets", f[0], "the name is used twice");
        const auto c = dealii::Utilities::split_string_list(f[1], ',');
        if (c.size() != 6)
          reject(
            "Mesh/Node sets",
            f[0] + ": " + f[1],
            "expected six numbers: lower corner x, y, z, upper corner x, y, z (m)");
        NodeSetBox box;
        box.name = f[0];
        for (unsigned int d = 0; d < 3; ++d)
          {
            box.lower[d] = io::parse_number(c[d], "Mesh/Node sets", f[1]);
            box.upper[d] = io::parse_number(c[d + 3], "Mesh/Node sets", f[1]);
            if (box.upper[d] < box.lower[d])
              reject(
                "Mesh/Node sets",
                f[0] + ": " + f[1],
                "each upper-corner coordinate must be >= the lower corner's");
          }
        node_sets.push_back(box);
      }
    prm.leave_subsection();
  }
  bool
  is_part_pattern(const std::string &file)
  {
    return std::filesystem::path(file).filename().string().find('*') !=
           std::string::npos;
  }

  std::string
  part_file(const std::string &pattern, const unsigned int k)
  {
    const auto star = pattern.rfind('*');
    return pattern.substr(0, star) + std::to_string(k) +
           pattern.substr(star + 1);
  }

} // namespace clbc::mesh
