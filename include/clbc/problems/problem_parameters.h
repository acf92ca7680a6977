// The "Problem" subsection, and all of a run's parameters together: each
// part declares and parses its own subsections.
#ifndef clbc_problems_problem_parameters_h
#define clbc_problems_problem_parameters_h

#include <clbc/fracture/fracture_parameters.h>
#include <clbc/io/checkpoint_parameters.h>
#include <clbc/io/output_parameters.h>
#include <clbc/lattice/material_parameters.h>
#include <clbc/loads/load_parameters.h>
#include <clbc/mesh/mesh_parameters.h>
#include <clbc/solvers/explicit_solver_parameters.h>
#include <clbc/solvers/static_solver_parameters.h>

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace clbc::problems
{
  struct ProblemParameters
  {
    std::string type; // "calibration check", "stress strain", "dynamic fracture"
    double      stop_fraction_after_peak;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };

  struct Parameters
  {
    mesh::MeshParameters                mesh;
    lattice::MaterialParameters         material;
    loads::BoundaryConditionParameters  boundary_conditions;
    loads::LoadParameters               loads;
    solvers::SolverParameters           solver;
    solvers::TimeParameters             time;
    fracture::FractureParameters        fracture;
    ProblemParameters                   problem;
    io::OutputParameters                output;
    io::CheckpointParameters            checkpoint;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// Parses and validates; throws std::invalid_argument naming the entry.
    void
    parse_parameters(dealii::ParameterHandler &prm,
                     const std::string        &prm_directory);
  };
} // namespace clbc::problems

#endif
