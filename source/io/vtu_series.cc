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
                       MPI_Comm           comm,
                       const bool         background)
    : directory(directory)
    , name(name)
    , comm(comm)
    , background(background)
  {
    on_root(comm, [&]() {
      ensure_directory(directory + "/vtu", "Output/Directory");
    });
  }

  VtuSeries::~VtuSeries()
  {
    if (pending && pending->piece.valid())
      pending->piece.wait();
  }

  void
  VtuSeries::write(const unsigned int  step,
                   const double        time,
                   const PieceWriter  &write_piece,
                   const RecordWriter &write_record)
  {
    finish();
    char number[16];
    std::snprintf(number, sizeof(number), "_%05u", step);
    pending               = std::make_unique<Pending>();
    pending->base         = name + number;
    pending->time         = time;
    pending->write_record = write_record;
    const std::string path =
      directory + "/vtu/" + pending->base + "." +
      std::to_string(Utilities::MPI::this_mpi_process(comm)) + ".vtu";
    // deferred: run now, or on a thread of its own (an exception is kept
    // in the future and rethrown by finish())
    pending->piece =
      std::async(background ? std::launch::async : std::launch::deferred,
                 [path, write_piece]() {
                   write_file_atomically(path, write_piece);
                 });
    if (!background)
      finish();
  }

  void
  VtuSeries::finish()
  {
    if (!pending)
      return;
    const auto         p       = std::move(pending); // done, whatever happens
    const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
    // every rank's piece must exist before the record that names it
    std::string error;
    try
      {
        p->piece.get();
      }
    catch (const std::exception &e)
      {
        error = e.what();
        if (error.empty())
          error = "unknown error";
      }
    for (const auto &e : Utilities::MPI::gather(comm, error, 0))
      if (!e.empty() && error.empty())
        error = e;
    on_root(comm, [&]() {
      if (!error.empty())
        throw std::runtime_error(error);
      std::vector<std::string> pieces;
      for (unsigned int r = 0; r < n_ranks; ++r)
        pieces.push_back(p->base + "." + std::to_string(r) + ".vtu");
      write_file_atomically(directory + "/vtu/" + p->base + ".pvtu",
                            [&](std::ostream &o) {
                              p->write_record(o, pieces);
                            });
      series.emplace_back(p->time, "vtu/" + p->base + ".pvtu");
      write_file_atomically(directory + "/" + name + ".pvd",
                            [&](std::ostream &o) {
                              DataOutBase::write_pvd_record(o, series);
                            });
    });
  }
} // namespace clbc::io
