#include <clbc/io/parameter_parsing.h>

#include <deal.II/base/utilities.h>

#include <cmath>
#include <stdexcept>

namespace clbc::io
{
  void
  reject(const std::string &entry, const std::string &value, const std::string &why)
  {
    throw std::invalid_argument("entry '" + entry + "' = '" + value +
                                "' is invalid: " + why);
  }

  double
  parse_number(const std::string &text,
               const std::string &entry,
               const std::string &item)
  {
    const std::string t = dealii::Utilities::trim(text);
    std::size_t       used = 0;
    double            v    = 0.;
    try
      {
        v = std::stod(t, &used);
      }
    catch (...)
      {
        used = 0;
      }
    if (t.empty() || used != t.size() || !std::isfinite(v))
      reject(entry, item, "'" + t + "' is not a finite number");
    return v;
  }

  dealii::Point<3>
  parse_point(const std::string &text, const std::string &entry)
  {
    const auto parts = dealii::Utilities::split_string_list(text, ',');
    if (parts.size() != 3)
      reject(entry, text, "expected three comma-separated coordinates x, y, z (m)");
    dealii::Point<3> p;
    for (unsigned int d = 0; d < 3; ++d)
      p[d] = parse_number(parts[d], entry, text);
    return p;
  }

  ComponentSet
  parse_components(const std::string &text, const std::string &entry)
  {
    ComponentSet c;
    for (const char ch : text)
      {
        if (ch == ' ')
          continue;
        if (ch < 'x' || ch > 'z')
          reject(entry,
                 text,
                 "components are written as letters from x, y, z (e.g. 'xy')");
        const unsigned int k = ch - 'x';
        for (unsigned int e : c)
          if (e == k)
            reject(entry, text, "component listed twice");
        c.push_back(k);
      }
    if (c.empty())
      reject(entry, text, "no component given (write e.g. 'z' or 'xyz')");
    return c;
  }

  std::vector<std::vector<std::string>>
  split_items(const std::string &text,
              const unsigned int n_fields,
              const std::string &entry,
              const std::string &example)
  {
    std::vector<std::vector<std::string>> items;
    for (const auto &item : dealii::Utilities::split_string_list(text, ';'))
      {
        if (item.empty())
          continue;
        std::vector<std::string> fields;
        std::string              rest = item;
        while (fields.size() + 1 < n_fields)
          {
            const auto colon = rest.find(':');
            if (colon == std::string::npos)
              reject(entry,
                     item,
                     "expected " + std::to_string(n_fields) +
                       " fields separated by ':', e.g. '" + example + "'");
            fields.push_back(dealii::Utilities::trim(rest.substr(0, colon)));
            rest = rest.substr(colon + 1);
          }
        fields.push_back(dealii::Utilities::trim(rest));
        for (const auto &f : fields)
          if (f.empty())
            reject(entry, item, "an empty field; expected e.g. '" + example + "'");
        items.push_back(fields);
      }
    return items;
  }
} // namespace clbc::io
