#include <clbc/io/output_parameters.h>
#include <clbc/io/parameter_parsing.h>

#include <deal.II/base/utilities.h>

#include <cmath>

namespace clbc::io
{
  using namespace dealii::Patterns;
  using dealii::ParameterHandler;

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
      "ParaView (and, in dynamic fracture, the crack surface series "
      "crack_surface.pvd). With 'Format' = hdf5 the same output goes to "
      "HDF5 files and XDMF series instead; false: no field output at all.");
    prm.declare_entry(
      "Format",
      "auto",
      Selection("auto|vtu|hdf5|vtu and hdf5"),
      "File format of the field output (when 'Write VTU' is true). 'vtu': "
      "vtu/<name>_<step>.<rank>.vtu pieces, a .pvtu record per step, "
      "solution.pvd and crack_surface.pvd (each piece holds each vertex of "
      "its cells once, the cell fields as cell data, float32 raw binary; "
      "about 60 bytes per cell and output step). 'hdf5': one HDF5 file per step "
      "for all ranks (hdf5/solution_<step>.h5, written collectively; the "
      "static mesh once in hdf5/solution_mesh.h5, each mesh vertex once; "
      "displacement and velocity as node fields, the others as cell fields) "
      "and the crack surface (hdf5/crack_surface_<step>.h5), listed with "
      "their times in solution.xdmf and crack_surface.xdmf (XDMF 2: "
      "ParaView's 'Xdmf Reader'), in double precision. 'vtu and hdf5': both. "
      "'auto': vtu for meshes of up to 200000 cells (the whole mesh), hdf5 "
      "above (doc/performance.md, section (i)).");
    prm.declare_entry(
      "Write in background",
      "false",
      Bool(),
      "Dynamic problems: each rank writes its VTU pieces on a second thread "
      "while the next time steps run; the .pvtu record and the .pvd naming "
      "them follow at the next output or at the end (a run killed in "
      "between lists only the complete steps). It pays where a core is idle: "
      "with every core stepping, the thread takes its time from them. The "
      "HDF5 files are written collectively and stay on the main thread.");
    prm.declare_entry(
      "VTU interval",
      "1",
      Integer(1),
      "Write VTU every this many load steps (static problems) or time steps "
      "(dynamic problems, unless 'Output time interval' is set).");
    prm.declare_entry(
      "Output time interval",
      "0",
      Double(0.),
      "Dynamic problems: simulated time between VTU outputs (s); 0: use 'VTU "
      "interval' in steps. The first and last states are always written.");
    prm.declare_entry(
      "Series interval",
      "10",
      Integer(1),
      "Dynamic problems: time steps between rows of energy.csv and crack.csv "
      "(crack.csv also gets a row whenever the crack grows).");
    prm.declare_entry(
      "Progress interval",
      "5",
      Double(0.),
      "Wall-clock seconds between progress lines of long runs (0: every "
      "series row).");
    prm.declare_entry(
      "Probe points",
      "",
      Anything(),
      "Dynamic problems: points 'x, y, z; x, y, z; ...' (m) whose nearest mesh "
      "vertex has its displacement written to probes.csv at every series row "
      "(columns time, p0_ux, p0_uy, p0_uz, p1_ux, ...). Empty: no probes.");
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
      "0: errors only; 1: set-up, load steps and progress; 2: Newton "
      "iterations; 3: linear solver details.");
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
    write_vtu                = prm.get_bool("Write VTU");
    const std::string format = prm.get("Format");
    format_auto              = format == "auto";
    format_vtu               = format == "vtu" || format == "vtu and hdf5";
    format_hdf5              = format == "hdf5" || format == "vtu and hdf5";
    write_in_background      = prm.get_bool("Write in background");
    vtu_interval             = prm.get_integer("VTU interval");
    output_time_interval     = prm.get_double("Output time interval");
    series_interval          = prm.get_integer("Series interval");
    progress_interval        = prm.get_double("Progress interval");
    probe_points.clear();
    for (const auto &p :
         dealii::Utilities::split_string_list(prm.get("Probe points"), ';'))
      if (!p.empty())
        probe_points.push_back(parse_point(p, "Output/Probe points"));
    regression_file = prm.get("Regression file");
    verbosity       = prm.get_integer("Verbosity");
    prm.leave_subsection();
  }
} // namespace clbc::io
