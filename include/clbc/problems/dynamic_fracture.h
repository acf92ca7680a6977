// The dynamic fracture problem: explicit central differences under the
// 'Loads' up to 'Time/End time', with a stable-step watch, the crack
// bookkeeping, the energy balance, VTU and crack-surface series, CSV series
// (energy.csv, crack.csv) and progress lines.
#ifndef clbc_problems_dynamic_fracture_h
#define clbc_problems_dynamic_fracture_h

#include <clbc/io/summary.h>
#include <clbc/problems/simulation.h>
#include <clbc/problems/uniaxial_test.h>

namespace clbc::problems
{
  /// Returns false when the run stopped before the end time (instability,
  /// non-finite forces, energy growth); results["stop_reason"] says why.
  bool
  run_dynamic_fracture(Simulation      &sim,
                       io::Json        &results,
                       RegressionLines &regression);
} // namespace clbc::problems

#endif
