#include <clbc/io/parameter_parsing.h>
#include <clbc/problems/problem_parameters.h>

namespace clbc::problems
{
  using namespace dealii::Patterns;
  using dealii::ParameterHandler;

  void
  ProblemParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Problem");
    prm.declare_entry(
      "Type",
      "calibration check",
      Selection("calibration check|stress strain|dynamic fracture"),
      "'calibration check': the paper's Section 6 uniaxial test; writes the "
      "apparent Young modulus and Poisson ratios. 'stress strain': pulls the "
      "specimen through the load steps until past the peak stress; writes "
      "stress_strain.csv, the peak stress and the strain at the peak. Both "
      "static problems load along 'Boundary conditions/Loaded component' and "
      "take the specimen's length, cross-section and lateral faces from the "
      "mesh's bounding box. 'dynamic fracture': explicit central differences "
      "under 'Loads' up to 'Time/End time', with the crack bookkeeping of "
      "'Fracture'; writes energy.csv, crack.csv and crack_surface.pvd.");
    prm.declare_entry(
      "Stop below fraction of peak",
      "0.7",
      Double(0., 1.),
      "'stress strain' ends once the stress has fallen below this fraction of "
      "the peak so far (dimensionless).");
    prm.leave_subsection();
  }

  void
  ProblemParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Problem");
    type                     = prm.get("Type");
    stop_fraction_after_peak = prm.get_double("Stop below fraction of peak");
    prm.leave_subsection();
  }

  void
  Parameters::declare_parameters(ParameterHandler &prm)
  {
    mesh::MeshParameters::declare_parameters(prm);
    lattice::MaterialParameters::declare_parameters(prm);
    loads::BoundaryConditionParameters::declare_parameters(prm);
    loads::LoadParameters::declare_parameters(prm);
    solvers::SolverParameters::declare_parameters(prm);
    solvers::TimeParameters::declare_parameters(prm);
    fracture::FractureParameters::declare_parameters(prm);
    ProblemParameters::declare_parameters(prm);
    io::OutputParameters::declare_parameters(prm);
    io::CheckpointParameters::declare_parameters(prm);
  }

  void
  Parameters::parse_parameters(ParameterHandler  &prm,
                               const std::string &prm_directory)
  {
    mesh.parse_parameters(prm, prm_directory);
    // the built-in box's lattice has a tensile strength of its own
    material.parse_parameters(prm, mesh.box_hexahedron());
    boundary_conditions.parse_parameters(prm);
    loads.parse_parameters(prm);
    solver.parse_parameters(prm);
    time.parse_parameters(prm);
    fracture.parse_parameters(prm);
    problem.parse_parameters(prm);
    output.parse_parameters(prm);
    checkpoint.parse_parameters(prm);
    loads.end_time = time.end_time;
    if (problem.type != "dynamic fracture")
      {
        const double d = boundary_conditions.prescribed_displacement;
        if (d == 0.)
          io::reject("Boundary conditions/Prescribed displacement",
                     "0",
                     "the uniaxial problems need a nonzero displacement (m) "
                     "to measure a response");
        if (problem.type == "stress strain" && d < 0.)
          io::reject("Boundary conditions/Prescribed displacement",
                     std::to_string(d),
                     "'stress strain' pulls the specimen: the displacement "
                     "must be > 0 (m)");
        // the Newton solves take the tangent from the exact cosines: with
        // the residual of the rounded ones they do not converge
        if (material.single_precision_cosines)
          io::reject("Potential/Reference cosine precision",
                     "single",
                     "the reduced path is for 'Problem/Type = dynamic "
                     "fracture'; the calibration check and the stress-strain "
                     "test solve for equilibrium with the exact tangent and "
                     "need 'double'");
      }
    for (const auto *list : {&loads.prescribed_displacement, &loads.prescribed_velocity})
      for (const auto &item : *list)
        if (!item.target.is_boundary && mesh.node_set(item.target.node_set) == nullptr)
          io::reject(list == &loads.prescribed_velocity ?
                       "Loads/Prescribed velocity" :
                       "Loads/Prescribed displacement",
                     item.text,
                     "no node set '" + item.target.node_set +
                       "' in 'Mesh/Node sets'");
  }
} // namespace clbc::problems
