#include <clbc/io/checkpoint_parameters.h>

#include <nlohmann/json.hpp>
#include <sstream>

namespace clbc::io
{
  using namespace dealii::Patterns;
  using dealii::ParameterHandler;

  void
  CheckpointParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoint");
    prm.declare_entry(
      "Every steps",
      "0",
      Integer(0),
      "Dynamic problems: write the whole state of the run (displacements, "
      "velocities, accelerations, time, time step, crack bookkeeping, the CSV "
      "rows and VTU and XDMF records so far) to checkpoint_<step>.h5 in "
      "'Output/Directory' every this many time steps; 0: off. 'clbc --restart "
      "FILE input.prm' continues from such a file. SIGTERM, SIGINT or SIGUSR1 "
      "always write one at the next step and end the run (exit code 3).");
    prm.declare_entry(
      "Every wall seconds",
      "0",
      Double(0.),
      "Dynamic problems: also write a checkpoint once this many wall-clock "
      "seconds have passed since the last one (or the start); 0: off.");
    prm.declare_entry(
      "Keep",
      "2",
      Integer(1),
      "The newest checkpoints kept (count, >= 1): older checkpoint_<step>.h5 "
      "files of the output directory are removed once a new one is complete.");
    prm.leave_subsection();
  }

  void
  CheckpointParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoint");
    every_steps        = prm.get_integer("Every steps");
    every_wall_seconds = prm.get_double("Every wall seconds");
    keep               = prm.get_integer("Keep");
    prm.leave_subsection();
  }

  namespace
  {
    // {"Section": {"Entry": {"value": ...}, "Sub": {...}}} -> values only
    nlohmann::json
    values_of(const nlohmann::json &tree)
    {
      nlohmann::json out = nlohmann::json::object();
      for (const auto &[name, node] : tree.items())
        if (node.is_object())
          out[name] = node.contains("value") && node["value"].is_string() ?
                        node["value"] :
                        values_of(node);
      return out;
    }
  } // namespace

  std::string
  restart_relevant_parameters(const ParameterHandler &prm)
  {
    std::ostringstream text;
    prm.print_parameters(text, ParameterHandler::OutputStyle::JSON);
    nlohmann::json values = values_of(nlohmann::json::parse(text.str()));
    values.erase("Checkpoint");
    if (values.contains("Output"))
      {
        const nlohmann::json probes =
          values["Output"].value("Probe points", "");
        values["Output"] = {{"Probe points", probes}};
      }
    if (values.contains("Time"))
      values["Time"].erase("End time");
    // an entry added since: at its default it is left out, so that the
    // checkpoints written before it (which hold no such entry) restart
    if (values.contains("Potential") &&
        values["Potential"].value("Reference cosine precision", "") == "double")
      values["Potential"].erase("Reference cosine precision");
    return values.dump(); // std::map order: canonical
  }
} // namespace clbc::io
