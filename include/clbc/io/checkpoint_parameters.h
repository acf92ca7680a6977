// The "Checkpoint" subsection: when a dynamic run writes its whole state to
// checkpoint_<step>.h5 in the output directory, how many files it keeps, and
// which input entries a restart may change.
#ifndef clbc_io_checkpoint_parameters_h
#define clbc_io_checkpoint_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace clbc::io
{
  struct CheckpointParameters
  {
    unsigned int every_steps;        // 0: off
    double       every_wall_seconds; // 0: off
    unsigned int keep;               // the newest files kept

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };

  /// The input a checkpoint must have been written with, as canonical JSON
  /// {"Section": {"Entry": "value", ...}, ...} of every entry's value, but
  /// for those a restart may change: the subsection 'Checkpoint', 'Output'
  /// but 'Output/Probe points' (the columns of probes.csv), and 'Time/End
  /// time' (a restart may run further).
  std::string
  restart_relevant_parameters(const dealii::ParameterHandler &prm);
} // namespace clbc::io

#endif
