// A time series kept in memory on every rank and written by rank 0. The
// first write, and the first after set_rows() (a restart), writes the file
// whole (temp + rename); later ones append only the rows added since, all of
// them whole lines in one write(2), so that writing costs what is new rather
// than the run's length and a killed run leaves whole rows. A failed append
// is cut back to the rows before it; a file changed behind the series' back
// (removed, or of another size) is written whole again. Every cell must be
// finite but in the columns that may be undefined, where NaN (written "nan")
// marks a value not defined yet, e.g. crack.csv's tip before the first
// facet; a write that meets any other NaN or infinity writes nothing and
// throws.
#ifndef clbc_io_csv_series_h
#define clbc_io_csv_series_h

#include <cstdint>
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

    /// Brings the file on rank 0 up to the rows so far; collective (a failed
    /// write, or a cell that must be finite and is not, throws on every rank:
    /// an Agreed<std::runtime_error> naming the file, column and row; the
    /// file then holds the rows of the last write that succeeded).
    void
    write(MPI_Comm comm);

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
    /// Replaces the rows (each of the columns' size); the next write()
    /// writes the file whole.
    void
    set_rows(const std::vector<std::vector<double>> &new_rows);

  private:
    /// Throws unless rows[first...] are finite where they must be.
    void
    check_finite(std::size_t first) const;
    /// Rows [first, end) as the file's lines (with the header if first = 0).
    std::string
    text(std::size_t first) const;
    void
    write_whole();
    /// Appends rows [n_on_disk, end); false if the file is not as written
    /// last (then nothing was appended).
    bool
    append();

    std::string                      path;
    std::vector<std::string>         columns;
    std::vector<bool>                may_be_nan; // per column
    std::vector<std::vector<double>> rows;
    // what the file holds (rank 0): its first n_on_disk rows, bytes_on_disk
    // long; whole: the next write writes it whole
    bool          whole         = true;
    std::size_t   n_on_disk     = 0;
    std::uint64_t bytes_on_disk = 0;
  };
} // namespace clbc::io

#endif
