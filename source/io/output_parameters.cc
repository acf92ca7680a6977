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
      "crack_surface.pvd).");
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
    write_vtu            = prm.get_bool("Write VTU");
    vtu_interval         = prm.get_integer("VTU interval");
    output_time_interval = prm.get_double("Output time interval");
    series_interval      = prm.get_integer("Series interval");
    progress_interval    = prm.get_double("Progress interval");
    probe_points.clear();
    for (const auto &p :
         dealii::Utilities::split_string_list(prm.get("Probe points"), ';'))
      if (!p.empty())
        probe_points.push_back(parse_point(p, "Output/Probe points"));
    regression_file      = prm.get("Regression file");
    verbosity            = prm.get_integer("Verbosity");
    prm.leave_subsection();
  }
} // namespace clbc::io
