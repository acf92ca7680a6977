#include <clbc/io/files.h>
#include <clbc/io/vtu_series.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>

#include <cstdio>

namespace clbc::io
{
  using namespace dealii;

  VtuSeries::VtuSeries(const std::string &directory,
                       const std::string &name,
                       MPI_Comm           comm)
    : directory(directory)
    , name(name)
    , comm(comm)
  {
    on_root(comm, [&]() {
      ensure_directory(directory + "/vtu", "Output/Directory");
    });
  }

  void
  VtuSeries::write(
    const unsigned int                          step,
    const double                                time,
    const std::function<void(std::ostream &)>  &write_piece,
    const std::function<void(std::ostream &, const std::vector<std::string> &)>
      &write_record)
  {
    const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    char               number[16];
    std::snprintf(number, sizeof(number), "_%05u", step);
    const std::string base  = name + number;
    auto              piece = [&](unsigned int r) {
      return base + "." + std::to_string(r) + ".vtu";
    };
    // every rank's piece must exist before the record that names it
    std::string error;
    try
      {
        write_file_atomically(directory + "/vtu/" + piece(rank), write_piece);
      }
    catch (const std::exception &e)
      {
        error = e.what();
      }
    for (const auto &e : Utilities::MPI::gather(comm, error, 0))
      if (!e.empty() && error.empty())
        error = e;
    on_root(comm, [&]() {
      if (!error.empty())
        throw std::runtime_error(error);
      std::vector<std::string> pieces;
      for (unsigned int r = 0; r < n_ranks; ++r)
        pieces.push_back(piece(r));
      write_file_atomically(directory + "/vtu/" + base + ".pvtu",
                            [&](std::ostream &o) { write_record(o, pieces); });
      series.emplace_back(time, "vtu/" + base + ".pvtu");
      write_file_atomically(directory + "/" + name + ".pvd",
                            [&](std::ostream &o) {
                              DataOutBase::write_pvd_record(o, series);
                            });
    });
  }
} // namespace clbc::io
