// The uniaxial test of a specimen: the paper's calibration check (Section 6,
// Table 1) and its quasi-static stress-strain curves (Fig. 8).
#ifndef clbc_problems_uniaxial_test_h
#define clbc_problems_uniaxial_test_h

#include <clbc/io/summary.h>
#include <clbc/problems/regression_lines.h>
#include <clbc/problems/simulation.h>

namespace clbc::problems
{
  /// Apparent E* and nu* from one small prescribed displacement (spec §5).
  void
  run_calibration_check(Simulation      &sim,
                        io::Json        &results,
                        RegressionLines &regression);

  /// Nominal stress-strain curve until past the peak; stress_strain.csv.
  /// Returns false when the load path could not be followed past the peak.
  bool
  run_stress_strain(Simulation      &sim,
                    io::Json        &results,
                    RegressionLines &regression);
} // namespace clbc::problems

#endif
