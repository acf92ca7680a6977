#include <clbc/loads/load_parameters.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/utilities.h>
#include <deal.II/lac/vector.h>

#include <cctype>
#include <map>

namespace clbc::loads
{
  using namespace dealii::Patterns;
  using dealii::ParameterHandler;
  using io::reject;

  std::string
  Target::describe() const
  {
    return is_boundary ? "boundary id " + std::to_string(boundary_id) :
                         "node set '" + node_set + "'";
  }

  namespace
  {
    // The expression must parse as a function of x, y, z, t.
    void
    check_expression(const std::string &expression,
                     const unsigned int n_components,
                     const std::string &entry,
                     const std::string &item)
    {
      try
        {
          dealii::FunctionParser<3> f(n_components);
          f.initialize("x,y,z,t",
                       expression,
                       std::map<std::string, double>(),
                       true);
          dealii::Vector<double> v(n_components);
          f.vector_value(dealii::Point<3>(), v);
        }
      catch (...)
        {
          reject(entry,
                 item,
                 "'" + expression +
                   "' is not a muParser expression of x, y, "
                   "z (m) and t (s)" +
                   (n_components > 1 ? " (" + std::to_string(n_components) +
                                         " expressions separated by ';')" :
                                       std::string()));
        }
    }

    std::vector<LoadItem>
    parse_list(const std::string &text,
               const std::string &entry,
               const std::string &example,
               const bool         boundary_only)
    {
      std::vector<LoadItem> items;
      for (const auto &f : io::split_items(text, 3, entry, example))
        {
          LoadItem item;
          item.text = f[0] + ": " + f[1] + ": " + f[2];
          if (std::isdigit(static_cast<unsigned char>(f[0][0])))
            {
              int id = -1;
              try
                {
                  id = std::stoi(f[0]);
                  if (std::to_string(id) != f[0])
                    id = -1;
                }
              catch (...)
                {}
              if (id < 0 || id > 255)
                reject(entry,
                       item.text,
                       "'" + f[0] + "' is not a boundary id (0 to 255)");
              item.target.is_boundary = true;
              item.target.boundary_id = id;
            }
          else if (boundary_only)
            reject(entry,
                   item.text,
                   "'" + f[0] +
                     "': a traction acts on boundary faces: give a "
                     "boundary id (a number), not a node set");
          else
            item.target.node_set = f[0];
          item.components = io::parse_components(f[1], entry);
          item.expression = f[2];
          check_expression(item.expression, 1, entry, item.text);
          items.push_back(item);
        }
      return items;
    }
  } // namespace

  void
  BoundaryConditionParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Boundary conditions");
    prm.declare_entry(
      "Fixed",
      "4: z",
      Anything(),
      "Static problems: boundaries held at zero displacement, a semicolon-"
      "separated list of 'boundary id: components', e.g. '4: z; 0: x'. Empty: "
      "none.");
    prm.declare_entry(
      "Pinned points",
      "0, 0, 0: xy; 1, 0, 0: y",
      Anything(),
      "Static problems: single vertices held at zero displacement, a "
      "semicolon-separated list of 'x, y, z: components' (m); each point must "
      "be a mesh vertex (within 1e-6 of the mesh size). Empty: none.");
    prm.declare_entry("Loaded boundary",
                      "5",
                      Integer(0, 255),
                      "Static problems: boundary id whose displacement is "
                      "prescribed; a bounding-box face of the specimen.");
    prm.declare_entry(
      "Loaded component",
      "z",
      Selection("x|y|z"),
      "Static problems: displacement component prescribed on the loaded "
      "boundary; the loaded face must be normal to it.");
    prm.declare_entry(
      "Prescribed displacement",
      "1e-6",
      Double(),
      "Static problems: final displacement of the loaded boundary (m), "
      "reached in 'Solver/Load steps' equal steps.");
    prm.leave_subsection();
  }

  void
  BoundaryConditionParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Boundary conditions");
    fixed.clear();
    pinned.clear();
    for (const auto &item :
         dealii::Utilities::split_string_list(prm.get("Fixed"), ';'))
      {
        const auto kv = dealii::Utilities::split_string_list(item, ':');
        if (kv.size() != 2)
          reject("Boundary conditions/Fixed",
                 item,
                 "expected 'boundary id: components', e.g. '4: z'");
        Fixed f;
        try
          {
            const int id = std::stoi(kv[0]);
            if (id < 0 || id > 255 || std::to_string(id) != kv[0])
              throw std::invalid_argument("");
            f.boundary_id = id;
          }
        catch (...)
          {
            reject("Boundary conditions/Fixed",
                   item,
                   "'" + kv[0] + "' is not a boundary id (0 to 255)");
          }
        f.components = io::parse_components(kv[1], "Boundary conditions/Fixed");
        fixed.push_back(f);
      }
    for (const auto &item :
         dealii::Utilities::split_string_list(prm.get("Pinned points"), ';'))
      {
        const auto kv = dealii::Utilities::split_string_list(item, ':');
        if (kv.size() != 2)
          reject("Boundary conditions/Pinned points",
                 item,
                 "expected 'x, y, z: components', e.g. '0, 0, 0: xy'");
        pinned.push_back(
          {io::parse_point(kv[0], "Boundary conditions/Pinned points"),
           io::parse_components(kv[1], "Boundary conditions/Pinned points")});
      }
    loaded_boundary         = prm.get_integer("Loaded boundary");
    loaded_component        = prm.get("Loaded component")[0] - 'x';
    prescribed_displacement = prm.get_double("Prescribed displacement");
    if (!std::isfinite(prescribed_displacement))
      reject("Boundary conditions/Prescribed displacement",
             prm.get("Prescribed displacement"),
             "must be finite (m)");
    for (const auto &f : fixed)
      if (f.boundary_id == loaded_boundary)
        for (const auto c : f.components)
          if (c == loaded_component)
            reject("Boundary conditions/Fixed",
                   prm.get("Fixed"),
                   "component " + std::string(1, char('x' + c)) +
                     " of boundary " + std::to_string(loaded_boundary) +
                     " is both fixed and loaded ('Loaded boundary', 'Loaded "
                     "component'): a degree of freedom takes one condition");
    prm.leave_subsection();
  }

  void
  LoadParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Loads");
    prm.declare_entry(
      "Prescribed displacement",
      "",
      Anything(),
      "Dynamic problems: displacements held at a function of time, a "
      "semicolon-separated list of 'target: components: expression', the "
      "target a boundary id (number) or a 'Mesh/Node sets' name, the "
      "expression a muParser function of x, y, z (m) and t (s) giving the "
      "displacement (m), e.g. 'left_support: xy: 0; 4: z: 1e-6 * t / 1e-4'. "
      "A degree of freedom may be prescribed by one item only.");
    prm.declare_entry(
      "Prescribed velocity",
      "",
      Anything(),
      "Dynamic problems: velocities held at a function of time, as "
      "'Prescribed displacement' (m/s), e.g. the ramp of the paper's Eq. 38: "
      "'load_patch: y: -0.065 * min(t / 196e-6, 1)'.");
    prm.declare_entry(
      "Traction",
      "",
      Anything(),
      "Dynamic problems: tractions on boundary faces, a semicolon-separated "
      "list of 'boundary id: components: expression' (Pa, a function of x, "
      "y, z, t applied to each listed component), turned into consistent "
      "nodal forces (one third of each triangle's area to each vertex), e.g. "
      "the ramp of Eq. 40: '3: y: 2.9e6 * min(t / 50e-6, 1)'.");
    prm.declare_entry(
      "Traction layers",
      "0",
      Integer(0, 20),
      "Dynamic problems: 0 applies each traction as consistent nodal forces "
      "on the loaded face's vertices; n > 0 spreads those forces n times over "
      "the cells at each node (each node's force to the vertices of its "
      "cells, in proportion to their volumes), into a layer about n cells "
      "deep. The traction expression is evaluated where each force lands, so "
      "the total is kept for a traction uniform in space; a share that lands "
      "on a prescribed degree of freedom is dropped. A lattice's surface cells under nodal forces "
      "carry them through few bonds and can over-stretch at loads the bulk "
      "bears (doc/validation/branching.md).");
    prm.declare_entry(
      "Initial velocity",
      "0; 0; 0",
      Anything(),
      "Dynamic problems: initial velocity field 'vx; vy; vz', three muParser "
      "expressions of x, y, z (m/s); t = 0.");
    prm.leave_subsection();
  }

  void
  LoadParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Loads");
    prescribed_displacement = parse_list(prm.get("Prescribed displacement"),
                                         "Loads/Prescribed displacement",
                                         "left_support: xy: 0",
                                         false);
    prescribed_velocity =
      parse_list(prm.get("Prescribed velocity"),
                 "Loads/Prescribed velocity",
                 "load_patch: y: -0.065 * min(t / 196e-6, 1)",
                 false);
    traction         = parse_list(prm.get("Traction"),
                          "Loads/Traction",
                          "3: y: 2.9e6 * min(t / 50e-6, 1)",
                          true);
    traction_layers  = prm.get_integer("Traction layers");
    initial_velocity = prm.get("Initial velocity");
    prm.leave_subsection();
    check_expression(initial_velocity,
                     3,
                     "Loads/Initial velocity",
                     initial_velocity);
  }
} // namespace clbc::loads
