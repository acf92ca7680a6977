// The run's parameters: one struct per .prm subsection, each declaring its
// entries (with units and valid ranges) and parsing them back.
#ifndef clbc_io_parameters_h
#define clbc_io_parameters_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <string>
#include <vector>

namespace clbc::io
{
  using dealii::ParameterHandler;

  struct MeshParameters
  {
    std::string               input_file; // empty: built-in box
    std::string               input_file_resolved;
    dealii::Point<3>          box_lower, box_upper;
    std::vector<unsigned int> box_subdivisions;
    double                    characteristic_length;
    bool                      boundary_ids_from_bounding_box;
    double                    degenerate_tolerance;
    std::string               partitioner;
    bool                      cuthill_mckee;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm, const std::string &prm_directory);
  };

  struct MaterialParameters
  {
    double young_modulus;
    double poisson_ratio;
    double density;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };

  struct PotentialParameters
  {
    std::string type; // "nonlinear" or "linear"
    double      p, q, cutoff, gamma;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };

  /// A component set of a Dirichlet condition: "x", "yz", "xyz", ...
  using ComponentSet = std::vector<unsigned int>;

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
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };

  struct SolverParameters
  {
    unsigned int load_steps;
    unsigned int max_newton_iterations;
    double       residual_tolerance;
    double       displacement_tolerance;
    double       stagnation_tolerance;
    unsigned int max_cutbacks;
    unsigned int max_line_search_steps;
    std::string  linear_solver; // auto, cg-amg, direct
    double       linear_tolerance;
    unsigned int max_linear_iterations;
    unsigned int direct_solver_max_dofs;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };

  struct ProblemParameters
  {
    std::string type; // "calibration check" or "stress strain"
    double      stop_fraction_after_peak;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };

  struct OutputParameters
  {
    std::string  directory;
    bool         write_vtu;
    unsigned int vtu_interval;
    std::string  regression_file;
    unsigned int verbosity;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };

  struct Parameters
  {
    MeshParameters              mesh;
    MaterialParameters          material;
    PotentialParameters         potential;
    BoundaryConditionParameters boundary_conditions;
    SolverParameters            solver;
    ProblemParameters           problem;
    OutputParameters            output;

    static void
    declare_parameters(ParameterHandler &prm);
    /// Parses and validates; throws std::invalid_argument naming the entry.
    void
    parse_parameters(ParameterHandler &prm, const std::string &prm_directory);
  };

  /// Parses "x", "xy", "xyz" into component indices; throws naming `entry`.
  ComponentSet
  parse_components(const std::string &text, const std::string &entry);
} // namespace clbc::io

#endif
