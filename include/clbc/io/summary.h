// summary.json: a run's key results and what produced them, as one ordered
// JSON object (nlohmann::json, Debian's nlohmann-json3-dev).
#ifndef clbc_io_summary_h
#define clbc_io_summary_h

#include <nlohmann/json.hpp>

namespace clbc::io
{
  /// Keys keep their insertion order, so summary.json reads top-down.
  using Json = nlohmann::ordered_json;
} // namespace clbc::io

#endif
