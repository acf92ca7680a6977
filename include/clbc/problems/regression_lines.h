// The key results a run writes to its regression file (`Output/Regression
// file`, what the application tests compare), in fixed format.
#ifndef clbc_problems_regression_lines_h
#define clbc_problems_regression_lines_h

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace clbc::problems
{
  /// Key results in fixed format for the regression file: name, value.
  using RegressionLines = std::vector<std::pair<std::string, std::string>>;

  /// `v` printed with the printf format `format` (one conversion).
  inline std::string
  fixed_format(const char *format, const double v)
  {
    char buf[64];
    std::snprintf(buf, sizeof(buf), format, v);
    return buf;
  }
} // namespace clbc::problems

#endif
