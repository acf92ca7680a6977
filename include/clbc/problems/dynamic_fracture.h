// The dynamic fracture problem: explicit central differences under the
// 'Loads' up to 'Time/End time', with a stable-step watch, the crack
// bookkeeping, the energy balance, VTU and crack-surface series, CSV series
// (energy.csv, crack.csv) and progress lines.
#ifndef clbc_problems_dynamic_fracture_h
#define clbc_problems_dynamic_fracture_h

#include <clbc/io/summary.h>
#include <clbc/problems/simulation.h>
#include <clbc/problems/regression_lines.h>

#include <string>

namespace clbc::problems
{
  struct RestartOptions
  {
    std::string restart_file; // a checkpoint to continue from; empty: t = 0
    std::string parameters;   // io::restart_relevant_parameters of the input
  };

  /// Returns false when the run stopped before the end time (instability,
  /// non-finite forces, energy growth, or SIGTERM/SIGINT/SIGUSR1: then
  /// results["interrupted"] is true and a checkpoint was written);
  /// results["stop_reason"] says why. Checkpoints as 'Checkpoint' asks.
  bool
  run_dynamic_fracture(Simulation           &sim,
                       io::Json             &results,
                       RegressionLines      &regression,
                       const RestartOptions &restart);
} // namespace clbc::problems

#endif
