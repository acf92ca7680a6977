#include <clbc/io/parameters.h>
#include <clbc/model/potential.h>

#include <deal.II/base/utilities.h>

#include <filesystem>
#include <stdexcept>

namespace clbc::io
{
  using dealii::Patterns::Anything;
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::List;
  using dealii::Patterns::Selection;

  namespace
  {
    [[noreturn]] void
    reject(const std::string &entry,
           const std::string &value,
           const std::string &why)
    {
      throw std::invalid_argument("entry '" + entry + "' = '" + value +
                                  "' is invalid: " + why);
    }

    dealii::Point<3>
    parse_point(const std::string &text, const std::string &entry)
    {
      const auto parts = dealii::Utilities::split_string_list(text, ',');
      if (parts.size() != 3)
        reject(entry,
               text,
               "expected three comma-separated coordinates x, y, z (m)");
      dealii::Point<3> p;
      for (unsigned int d = 0; d < 3; ++d)
        try
          {
            p[d] = std::stod(parts[d]);
          }
        catch (...)
          {
            reject(entry, text, "'" + parts[d] + "' is not a number");
          }
      return p;
    }
  } // namespace

  ComponentSet
  parse_components(const std::string &text, const std::string &entry)
  {
    ComponentSet c;
    for (const char ch : text)
      {
        if (ch == ' ')
          continue;
        if (ch < 'x' || ch > 'z')
          reject(entry,
                 text,
                 "components are written as letters from x, y, z (e.g. 'xy')");
        const unsigned int k = ch - 'x';
        for (unsigned int e : c)
          if (e == k)
            reject(entry, text, "component listed twice");
        c.push_back(k);
      }
    if (c.empty())
      reject(entry, text, "no component given (write e.g. 'z' or 'xyz')");
    return c;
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
      "of the .prm file. Empty: the built-in box below.");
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
      "Target edge length for meshing a .geo file (m), > 0; sets Gmsh's "
      "Mesh.CharacteristicLengthMin and Max.");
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
      "Cells whose |volume| is below this fraction of the mean cell volume, "
      "or whose volume is negative, are refused (dimensionless, 0 to 1).");
    prm.declare_entry(
      "Partitioner",
      "metis",
      Selection("metis|zoltan"),
      "Graph partitioner distributing the cells over MPI ranks.");
    prm.declare_entry(
      "Renumber Cuthill-McKee",
      "true",
      Bool(),
      "Reorder the degrees of freedom, and with them the lattice arrays, by "
      "Cuthill-McKee for memory locality and matrix bandwidth.");
    prm.leave_subsection();
  }

  void
  MeshParameters::parse_parameters(ParameterHandler  &prm,
                                   const std::string &prm_directory)
  {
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
        if (!std::filesystem::is_regular_file(p))
          reject("Mesh/Input file", input_file, "no such file: " + p.string());
      }
    box_lower =
      parse_point(prm.get("Box lower corner"), "Mesh/Box lower corner");
    box_upper =
      parse_point(prm.get("Box upper corner"), "Mesh/Box upper corner");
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
    boundary_ids_from_bounding_box = prm.get("Boundary ids") == "bounding box";
    degenerate_tolerance = prm.get_double("Degenerate cell tolerance");
    partitioner          = prm.get("Partitioner");
    cuthill_mckee        = prm.get_bool("Renumber Cuthill-McKee");
    prm.leave_subsection();
  }

  void
  MaterialParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Material");
    prm.declare_entry(
      "Young modulus",
      "10e9",
      Double(),
      "Young's modulus E of the continuum the lattice reproduces (Pa), > 0.");
    prm.declare_entry(
      "Poisson ratio",
      "0.2",
      Double(),
      "Poisson's ratio nu (dimensionless), -1 < nu < 1/2. The three-body "
      "constant vanishes at nu = 1/4 and is negative above.");
    prm.declare_entry(
      "Density",
      "2400",
      Double(),
      "Mass density (kg/m^3), > 0; used by the dynamic solvers.");
    prm.leave_subsection();
  }

  void
  MaterialParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Material");
    young_modulus = prm.get_double("Young modulus");
    poisson_ratio = prm.get_double("Poisson ratio");
    density       = prm.get_double("Density");
    prm.leave_subsection();
    model::validate_elastic_constants(young_modulus, poisson_ratio);
    if (!(density > 0.) || !std::isfinite(density))
      reject("Material/Density",
             std::to_string(density),
             "must be a finite number > 0 (kg/m^3)");
  }

  void
  PotentialParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Potential");
    prm.declare_entry(
      "Type",
      "nonlinear",
      Selection("nonlinear|linear"),
      "'nonlinear': the modified Stillinger-Weber potential with cut-off "
      "(paper Eq. 3), which fractures; 'linear': its harmonic version "
      "(Eq. 4), purely elastic.");
    prm.declare_entry("p",
                      "12",
                      Double(),
                      "Repulsive exponent of the two-body term, p > q.");
    prm.declare_entry("q",
                      "6",
                      Double(),
                      "Attractive exponent of the two-body term, q > 0.");
    prm.declare_entry(
      "Cut-off",
      "1.05",
      Double(),
      "Normalised cut-off r0 (bond length / reference length), > 1: a bond "
      "at or beyond it carries no force, nor do the angles it spans.");
    prm.declare_entry("gamma",
                      "0.8",
                      Double(),
                      "Decay constant of the three-body term, > 0.");
    prm.leave_subsection();
  }

  void
  PotentialParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Potential");
    type   = prm.get("Type");
    p      = prm.get_double("p");
    q      = prm.get_double("q");
    cutoff = prm.get_double("Cut-off");
    gamma  = prm.get_double("gamma");
    prm.leave_subsection();
    if (type == "nonlinear")
      model::validate(model::NonlinearShape{p, q, cutoff, gamma});
  }

  void
  BoundaryConditionParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Boundary conditions");
    prm.declare_entry(
      "Fixed",
      "4: z",
      Anything(),
      "Boundaries held at zero displacement: a semicolon-separated list of "
      "'boundary id: components', e.g. '4: z; 0: x'. Empty: none.");
    prm.declare_entry(
      "Pinned points",
      "0, 0, 0: xy; 1, 0, 0: y",
      Anything(),
      "Single vertices held at zero displacement: a semicolon-separated list "
      "of 'x, y, z: components' (m); each point must be a mesh vertex (within "
      "1e-6 of the mesh size). Empty: none.");
    prm.declare_entry("Loaded boundary",
                      "5",
                      Integer(0, 255),
                      "Boundary id whose displacement is prescribed.");
    prm.declare_entry(
      "Loaded component",
      "z",
      Selection("x|y|z"),
      "Displacement component prescribed on the loaded boundary.");
    prm.declare_entry(
      "Prescribed displacement",
      "1e-6",
      Double(),
      "Final displacement of the loaded boundary (m), reached in "
      "'Solver/Load steps' equal steps.");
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
        f.components = parse_components(kv[1], "Boundary conditions/Fixed");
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
          {parse_point(kv[0], "Boundary conditions/Pinned points"),
           parse_components(kv[1], "Boundary conditions/Pinned points")});
      }
    loaded_boundary         = prm.get_integer("Loaded boundary");
    loaded_component        = prm.get("Loaded component")[0] - 'x';
    prescribed_displacement = prm.get_double("Prescribed displacement");
    if (!std::isfinite(prescribed_displacement))
      reject("Boundary conditions/Prescribed displacement",
             prm.get("Prescribed displacement"),
             "must be finite (m)");
    prm.leave_subsection();
  }

  void
  SolverParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Solver");
    prm.declare_entry(
      "Load steps",
      "1",
      Integer(1),
      "Equal increments of the prescribed displacement (>= 1).");
    prm.declare_entry(
      "Max Newton iterations",
      "25",
      Integer(1),
      "Newton iterations per load step before the step is cut back.");
    prm.declare_entry(
      "Residual tolerance",
      "1e-10",
      Double(0., 1.),
      "Newton converges when the norm of the out-of-balance force on the free "
      "degrees of freedom is below this fraction of the norm of the internal "
      "force (dimensionless).");
    prm.declare_entry(
      "Displacement tolerance",
      "1e-10",
      Double(0., 1.),
      "Newton also converges when its correction is below this fraction of "
      "the displacement (dimensionless). At strains of 1e-6 the residual "
      "stagnates near 1e-10 of the internal force (the displacement is carried "
      "in positions X + u to 1e-16 |X|); this criterion ends the iteration there.");
    prm.declare_entry(
      "Stagnation tolerance",
      "1e-6",
      Double(0., 1.),
      "Newton also converges when the residual ratio is below this value and "
      "fell by less than half in the last iteration: the round-off floor of an "
      "ill-conditioned tangent (dimensionless; 0 disables).");
    prm.declare_entry(
      "Max cut-backs",
      "6",
      Integer(0, 30),
      "Times a load step that does not converge is halved before giving up.");
    prm.declare_entry(
      "Max line search steps",
      "8",
      Integer(0, 30),
      "Backtracking halvings of a Newton step that does not reduce the "
      "out-of-balance force.");
    prm.declare_entry(
      "Linear solver",
      "auto",
      Selection("auto|cg-amg|direct"),
      "'cg-amg': conjugate gradients with ML algebraic multigrid given the six "
      "rigid-body modes; 'direct': Amesos KLU; 'auto': direct up to "
      "'Direct solver max DoFs', else cg-amg.");
    prm.declare_entry(
      "Linear tolerance",
      "1e-10",
      Double(0., 1.),
      "CG stops at this fraction of the initial linear residual.");
    prm.declare_entry("Max linear iterations",
                      "5000",
                      Integer(1),
                      "CG iteration limit.");
    prm.declare_entry(
      "Direct solver max DoFs",
      "3000",
      Integer(0),
      "Largest number of degrees of freedom 'auto' solves directly.");
    prm.leave_subsection();
  }

  void
  SolverParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Solver");
    load_steps             = prm.get_integer("Load steps");
    max_newton_iterations  = prm.get_integer("Max Newton iterations");
    residual_tolerance     = prm.get_double("Residual tolerance");
    displacement_tolerance = prm.get_double("Displacement tolerance");
    stagnation_tolerance   = prm.get_double("Stagnation tolerance");
    max_cutbacks           = prm.get_integer("Max cut-backs");
    max_line_search_steps  = prm.get_integer("Max line search steps");
    linear_solver          = prm.get("Linear solver");
    linear_tolerance       = prm.get_double("Linear tolerance");
    max_linear_iterations  = prm.get_integer("Max linear iterations");
    direct_solver_max_dofs = prm.get_integer("Direct solver max DoFs");
    prm.leave_subsection();
  }

  void
  ProblemParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Problem");
    prm.declare_entry(
      "Type",
      "calibration check",
      Selection("calibration check|stress strain"),
      "'calibration check': the paper's Section 6 uniaxial test; writes the "
      "apparent Young modulus and Poisson ratios. 'stress strain': pulls the "
      "specimen through the load steps until past the peak stress; writes "
      "stress_strain.csv, the peak stress and the strain at the peak. Both "
      "load along 'Boundary conditions/Loaded component' and take the specimen's "
      "length, cross-section and lateral faces from the mesh's bounding box.");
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
  OutputParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    prm.declare_entry(
      "Directory",
      "output",
      Anything(),
      "Directory for summary.json, CSV series and VTU files, created if "
      "missing; relative to the working directory.");
    prm.declare_entry(
      "Write VTU",
      "true",
      Bool(),
      "Write VTU pieces, a PVTU record per output step and a .pvd series for "
      "ParaView.");
    prm.declare_entry("VTU interval",
                      "1",
                      Integer(1),
                      "Write VTU every this many load steps.");
    prm.declare_entry(
      "Regression file",
      "",
      Anything(),
      "If not empty, a plain-text file (relative to the working directory) "
      "receiving the run's key results in fixed format, for regression tests.");
    prm.declare_entry(
      "Verbosity",
      "1",
      Integer(0, 3),
      "0: errors only; 1: set-up and load steps; 2: Newton iterations; "
      "3: linear solver details.");
    prm.leave_subsection();
  }

  void
  OutputParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    directory = prm.get("Directory");
    if (directory.empty())
      reject("Output/Directory",
             directory,
             "must name a directory (use '.' for the working directory)");
    write_vtu       = prm.get_bool("Write VTU");
    vtu_interval    = prm.get_integer("VTU interval");
    regression_file = prm.get("Regression file");
    verbosity       = prm.get_integer("Verbosity");
    prm.leave_subsection();
  }

  void
  Parameters::declare_parameters(ParameterHandler &prm)
  {
    MeshParameters::declare_parameters(prm);
    MaterialParameters::declare_parameters(prm);
    PotentialParameters::declare_parameters(prm);
    BoundaryConditionParameters::declare_parameters(prm);
    SolverParameters::declare_parameters(prm);
    ProblemParameters::declare_parameters(prm);
    OutputParameters::declare_parameters(prm);
  }

  void
  Parameters::parse_parameters(ParameterHandler  &prm,
                               const std::string &prm_directory)
  {
    mesh.parse_parameters(prm, prm_directory);
    material.parse_parameters(prm);
    potential.parse_parameters(prm);
    boundary_conditions.parse_parameters(prm);
    solver.parse_parameters(prm);
    problem.parse_parameters(prm);
    output.parse_parameters(prm);
    const double d = boundary_conditions.prescribed_displacement;
    if (d == 0.)
      reject(
        "Boundary conditions/Prescribed displacement",
        "0",
        "the uniaxial problems need a nonzero displacement (m) to measure a response");
    if (problem.type == "stress strain" && d < 0.)
      reject(
        "Boundary conditions/Prescribed displacement",
        std::to_string(d),
        "'stress strain' pulls the specimen: the displacement must be > 0 (m)");
  }
} // namespace clbc::io
