// A time series kept in memory on rank 0 and written whole (temp + rename)
// whenever asked, so the CSV on disk is never half-written.
#ifndef clbc_io_csv_series_h
#define clbc_io_csv_series_h

#include <mpi.h>

#include <string>
#include <vector>

namespace clbc::io
{
  class CsvSeries
  {
  public:
    CsvSeries(const std::string &path, const std::vector<std::string> &columns);

    /// Appends a row (rank 0 keeps it; other ranks may call it too).
    void
    add_row(const std::vector<double> &values);

    /// Writes the file from rank 0; collective (a failed write ends every
    /// rank).
    void
    write(MPI_Comm comm) const;

    std::size_t
    n_rows() const
    {
      return rows.size();
    }

    /// The rows so far and the columns, for checkpoints.
    const std::vector<std::vector<double>> &
    all_rows() const
    {
      return rows;
    }
    const std::vector<std::string> &
    column_names() const
    {
      return columns;
    }
    /// Replaces the rows (each of the columns' size).
    void
    set_rows(const std::vector<std::vector<double>> &new_rows);

  private:
    std::string                      path;
    std::vector<std::string>         columns;
    std::vector<std::vector<double>> rows;
  };
} // namespace clbc::io

#endif
