// Helpers every part's parameter parsing shares: errors that name the entry,
// points, component letters and the list syntax "target: components: value".
#ifndef clbc_io_parameter_parsing_h
#define clbc_io_parameter_parsing_h

#include <deal.II/base/point.h>

#include <string>
#include <vector>

namespace clbc::io
{
  /// Throws std::invalid_argument: "entry 'E' = 'V' is invalid: why".
  [[noreturn]] void
  reject(const std::string &entry, const std::string &value, const std::string &why);

  /// "x, y, z" (m) into a point; throws naming `entry`.
  dealii::Point<3>
  parse_point(const std::string &text, const std::string &entry);

  /// A component set: "x", "yz", "xyz" -> {0}, {1, 2}, {0, 1, 2}.
  using ComponentSet = std::vector<unsigned int>;

  /// Parses "x", "xy", "xyz" into component indices; throws naming `entry`.
  ComponentSet
  parse_components(const std::string &text, const std::string &entry);

  /// A finite number; throws naming `entry` (and `item` as the value shown).
  double
  parse_number(const std::string &text,
               const std::string &entry,
               const std::string &item);

  /// Splits a ';'-separated list of items of the form "head: rest" at the
  /// first n_fields - 1 colons (the last field may contain colons, e.g. a
  /// muParser "a ? b : c"). Empty items are skipped; an item with too few
  /// fields throws naming `entry` and showing `example`.
  std::vector<std::vector<std::string>>
  split_items(const std::string &text,
              unsigned int       n_fields,
              const std::string &entry,
              const std::string &example);
} // namespace clbc::io

#endif
