// summary.json: a run's key results and what produced them, as one ordered
// JSON object (nlohmann::json, Debian's nlohmann-json3-dev).
#ifndef clbc_io_summary_h
#define clbc_io_summary_h

#include <nlohmann/json.hpp>
#include <string>

namespace clbc::io
{
  /// Keys keep their insertion order, so summary.json reads top-down.
  using Json = nlohmann::ordered_json;

  /// The key path ("timings_rank0/forces_s", "traction_areas/1") of the first
  /// number in `j` that is NaN or infinite, "" if none. nlohmann::json would
  /// write such a number as null, the mark of an undefined value: a value
  /// that is defined must be finite, and an undefined one is set to null.
  std::string
  first_non_finite(const Json &j);

  /// Sets every NaN or infinite number in `j` to null (for the summary of a
  /// failed run, whose error names the first of them).
  void
  null_non_finite(Json &j);

  /// Writes `j` to `path` (temp + rename); throws std::runtime_error naming
  /// the file and the key if a number in it is not finite, writing nothing.
  void
  write_summary_file(const std::string &path, const Json &j);
} // namespace clbc::io

#endif
