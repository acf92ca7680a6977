// Boundary conditions and loads: the static problems' "Boundary conditions"
// (zero and prescribed displacements for the uniaxial tests) and the dynamic
// problems' "Loads" (prescribed displacement or velocity on boundary ids or
// node sets, tractions on boundary ids, initial velocities), all as muParser
// expressions.
#ifndef clbc_loads_load_parameters_h
#define clbc_loads_load_parameters_h

#include <clbc/io/parameter_parsing.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace clbc::loads
{
  using io::ComponentSet;

  /// The static problems' Dirichlet conditions.
  struct BoundaryConditionParameters
  {
    struct Fixed
    {
      unsigned int boundary_id;
      ComponentSet components;
    };
    struct Pinned
    {
      dealii::Point<3> location;
      ComponentSet     components;
    };
    std::vector<Fixed>  fixed;
    std::vector<Pinned> pinned;
    unsigned int        loaded_boundary;
    unsigned int        loaded_component;
    double              prescribed_displacement;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };

  /// Where a load acts: a boundary id or a named node set.
  struct Target
  {
    bool         is_boundary = false;
    unsigned int boundary_id = 0;
    std::string  node_set; // when !is_boundary

    std::string
    describe() const;
  };

  /// One item of a load list: target, components and a muParser expression
  /// of x, y, z, t.
  struct LoadItem
  {
    Target       target;
    ComponentSet components;
    std::string  expression;
    std::string  text; // the item as written, for messages
  };

  /// The dynamic problems' loads.
  struct LoadParameters
  {
    std::vector<LoadItem> prescribed_displacement; // m
    std::vector<LoadItem> prescribed_velocity;     // m/s
    std::vector<LoadItem> traction;                // Pa, boundary ids only
    unsigned int          traction_layers;  // cell layers it spreads over
    std::string           initial_velocity; // "vx; vy; vz"
    /// 'Time/End time' (s), set by problems::Parameters: the loads must be
    /// finite on [0, end_time]
    double end_time = 0.;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };
} // namespace clbc::loads

#endif
