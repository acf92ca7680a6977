#include <clbc/io/files.h>
#include <clbc/io/summary.h>

#include <cmath>
#include <stdexcept>

namespace clbc::io
{
  namespace
  {
    std::string
    find_non_finite(const Json &j, const std::string &path, double &value)
    {
      if (j.is_number_float())
        {
          value = j.get<double>();
          return std::isfinite(value) ? std::string() : path;
        }
      const std::string prefix = path.empty() ? path : path + "/";
      if (j.is_object())
        for (const auto &item : j.items())
          {
            const std::string found =
              find_non_finite(item.value(), prefix + item.key(), value);
            if (!found.empty())
              return found;
          }
      if (j.is_array())
        for (std::size_t k = 0; k < j.size(); ++k)
          {
            const std::string found =
              find_non_finite(j[k], prefix + std::to_string(k), value);
            if (!found.empty())
              return found;
          }
      return "";
    }
  } // namespace

  std::string
  first_non_finite(const Json &j)
  {
    double value;
    return find_non_finite(j, "", value);
  }

  void
  null_non_finite(Json &j)
  {
    if (j.is_number_float() && !std::isfinite(j.get<double>()))
      j = nullptr;
    else if (j.is_structured())
      for (auto &value : j)
        null_non_finite(value);
  }

  void
  write_summary_file(const std::string &path, const Json &j)
  {
    double            value = 0.;
    const std::string key   = find_non_finite(j, "", value);
    if (!key.empty())
      throw std::runtime_error(
        "'" + path + "': the value of '" + key + "' is " +
        (std::isnan(value) ? "NaN" : "infinite") +
        ", where a defined value must be finite (an undefined one is "
        "null): the file is not written");
    write_file_atomically(path,
                          [&](std::ostream &o) { o << j.dump(2) << "\n"; });
  }
} // namespace clbc::io
