#include <clbc/io/csv_series.h>
#include <clbc/io/files.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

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
      throw std::logic_error(
        "CsvSeries: row size differs from the columns of " + path);
    rows.push_back(values);
  }

  void
  CsvSeries::set_rows(const std::vector<std::vector<double>> &new_rows)
  {
    for (const auto &r : new_rows)
      if (r.size() != columns.size())
        throw std::logic_error(
          "CsvSeries: row size differs from the columns of " + path);
    rows  = new_rows;
    whole = true; // the file may hold rows these do not
  }

  void
  CsvSeries::check_finite(const std::size_t first) const
  {
    for (std::size_t i = first; i < rows.size(); ++i)
      for (std::size_t k = 0; k < columns.size(); ++k)
        if (!std::isfinite(rows[i][k]) &&
            !(std::isnan(rows[i][k]) && may_be_nan[k]))
          {
            std::ostringstream m;
            m << "'" << path << "': the value of '" << columns[k] << "' in row "
              << i + 1 << " (" << columns[0] << " = " << rows[i][0] << ") is "
              << (std::isnan(rows[i][k]) ? "NaN" : "infinite")
              << ", where a defined value must be finite: the file is not "
                 "written";
            throw std::runtime_error(m.str());
          }
  }

  std::string
  CsvSeries::text(const std::size_t first) const
  {
    std::ostringstream o;
    if (first == 0)
      {
        for (std::size_t k = 0; k < columns.size(); ++k)
          o << (k ? "," : "") << columns[k];
        o << '\n';
      }
    o << std::setprecision(17); // round-trip exact
    for (std::size_t i = first; i < rows.size(); ++i)
      {
        for (std::size_t k = 0; k < rows[i].size(); ++k)
          {
            if (k)
              o << ',';
            if (std::isnan(rows[i][k]))
              o << "nan";
            else
              o << rows[i][k];
          }
        o << '\n';
      }
    return o.str();
  }

  void
  CsvSeries::write_whole()
  {
    const std::string t = text(0);
    write_file_atomically(path, [&](std::ostream &o) { o << t; });
    whole         = false;
    n_on_disk     = rows.size();
    bytes_on_disk = t.size();
  }

  bool
  CsvSeries::append()
  {
    const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd < 0)
      return false;
    struct stat st;
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) ||
        std::uint64_t(st.st_size) != bytes_on_disk)
      {
        ::close(fd);
        return false;
      }
    // The new rows in one write(2), straight to the kernel: no stream
    // buffer of ours can hold a part of a row when the process is killed.
    const std::string t     = text(n_on_disk);
    std::size_t       done  = 0;
    int               error = 0;
    while (done < t.size() && error == 0)
      {
        const ssize_t n = ::write(fd, t.data() + done, t.size() - done);
        if (n > 0)
          done += n;
        else if (n < 0 && errno != EINTR)
          error = errno;
        else if (n == 0)
          error = EIO;
      }
    if (::close(fd) != 0 && error == 0)
      error = errno;
    if (error != 0)
      {
        // cut a partial row off: the file keeps the rows of the last write
        if (::truncate(path.c_str(), off_t(bytes_on_disk)) != 0)
          whole = true;
        throw std::runtime_error("writing file '" + path +
                                 "' failed: " + std::strerror(error));
      }
    n_on_disk = rows.size();
    bytes_on_disk += t.size();
    return true;
  }

  void
  CsvSeries::write(MPI_Comm comm)
  {
    on_root(comm, [&]() {
      check_finite(whole ? 0 : n_on_disk);
      if (whole)
        write_whole();
      else if (n_on_disk < rows.size() && !append())
        write_whole();
    });
  }
} // namespace clbc::io
