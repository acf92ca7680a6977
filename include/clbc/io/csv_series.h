// A time series kept in memory on rank 0 and written whole (temp + rename)
// whenever asked, so the CSV on disk is never half-written. Every cell must
// be finite but in the columns that may be undefined, where NaN (written
// "nan") marks a value not defined yet, e.g. crack.csv's tip before the
// first facet; a write that meets any other NaN or infinity writes nothing
// and throws.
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
    /// `may_be_undefined`: the columns that may hold NaN; by default the
    /// ones documented so (doc/user-guide.md, crack.csv): tip_x, tip_y,
    /// tip_z and front_position.
    CsvSeries(const std::string              &path,
              const std::vector<std::string> &columns,
              const std::vector<std::string> &may_be_undefined =
                {"tip_x", "tip_y", "tip_z", "front_position"});

    /// Appends a row (rank 0 keeps it; other ranks may call it too).
    void
    add_row(const std::vector<double> &values);

    /// Writes the file from rank 0; collective (a failed write, or a cell
    /// that must be finite and is not, throws on every rank: an
    /// Agreed<std::runtime_error> naming the file, column and row).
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
    std::vector<bool>                may_be_nan; // per column
    std::vector<std::vector<double>> rows;
  };
} // namespace clbc::io

#endif
