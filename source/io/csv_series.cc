#include <clbc/io/csv_series.h>
#include <clbc/io/files.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace clbc::io
{
  CsvSeries::CsvSeries(const std::string              &path,
                       const std::vector<std::string> &columns,
                       const std::vector<std::string> &may_be_undefined)
    : path(path)
    , columns(columns)
  {
    for (const auto &c : columns)
      may_be_nan.push_back(std::find(may_be_undefined.begin(),
                                     may_be_undefined.end(),
                                     c) != may_be_undefined.end());
  }

  void
  CsvSeries::add_row(const std::vector<double> &values)
  {
    if (values.size() != columns.size())
      throw std::logic_error("CsvSeries: row size differs from the columns of " + path);
    rows.push_back(values);
  }

  void
  CsvSeries::set_rows(const std::vector<std::vector<double>> &new_rows)
  {
    for (const auto &r : new_rows)
      if (r.size() != columns.size())
        throw std::logic_error(
          "CsvSeries: row size differs from the columns of " + path);
    rows = new_rows;
  }

  void
  CsvSeries::write(MPI_Comm comm) const
  {
    on_root(comm, [&]() {
      for (std::size_t i = 0; i < rows.size(); ++i)
        for (std::size_t k = 0; k < columns.size(); ++k)
          if (!std::isfinite(rows[i][k]) &&
              !(std::isnan(rows[i][k]) && may_be_nan[k]))
            {
              std::ostringstream m;
              m << "'" << path << "': the value of '" << columns[k]
                << "' in row " << i + 1 << " (" << columns[0] << " = "
                << rows[i][0] << ") is "
                << (std::isnan(rows[i][k]) ? "NaN" : "infinite")
                << ", where a defined value must be finite: the file is not "
                   "written";
              throw std::runtime_error(m.str());
            }
      write_file_atomically(path, [&](std::ostream &o) {
        for (std::size_t k = 0; k < columns.size(); ++k)
          o << (k ? "," : "") << columns[k];
        o << '\n' << std::setprecision(17); // round-trip exact
        for (const auto &r : rows)
          {
            for (std::size_t k = 0; k < r.size(); ++k)
              {
                if (k)
                  o << ',';
                if (std::isnan(r[k]))
                  o << "nan";
                else
                  o << r[k];
              }
            o << '\n';
          }
      });
    });
  }
} // namespace clbc::io
