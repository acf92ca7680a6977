#include <clbc/io/csv_series.h>
#include <clbc/io/files.h>

#include <cmath>
#include <iomanip>
#include <stdexcept>

namespace clbc::io
{
  CsvSeries::CsvSeries(const std::string              &path,
                       const std::vector<std::string> &columns)
    : path(path)
    , columns(columns)
  {}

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
