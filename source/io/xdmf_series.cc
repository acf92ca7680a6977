#include <clbc/io/files.h>
#include <clbc/io/xdmf_series.h>

#include <deal.II/base/mpi.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace clbc::io
{
  XdmfSeries::XdmfSeries(const std::string &directory,
                         const std::string &name,
                         MPI_Comm           comm)
    : directory(directory)
    , name(name)
    , comm(comm)
  {
    on_root(comm, [&]() {
      ensure_directory(directory + "/hdf5", "Output/Directory");
    });
  }

  std::string
  XdmfSeries::h5_file(const unsigned int step) const
  {
    char number[16];
    std::snprintf(number, sizeof(number), "_%05u", step);
    return "hdf5/" + name + number + ".h5";
  }

  std::string
  XdmfSeries::path(const std::string &h5_file) const
  {
    return directory + "/" + h5_file;
  }

  void
  XdmfSeries::add(const std::string &grid)
  {
    on_root(comm, [&]() {
      grids.push_back(grid);
      write_file_atomically(
        directory + "/" + name + ".xdmf", [&](std::ostream &o) {
          o << "<?xml version=\"1.0\" ?>\n"
            << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
            << "<Xdmf Version=\"2.0\">\n"
            << "  <Domain>\n"
            << "    <Grid Name=\"" << name
            << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
          for (const auto &g : grids)
            o << g;
          o << "    </Grid>\n"
            << "  </Domain>\n"
            << "</Xdmf>\n";
        });
    });
  }

  void
  publish_on_root(MPI_Comm                        comm,
                  const std::vector<std::string> &paths,
                  const std::string              &local_error)
  {
    std::string error;
    for (const auto &e : dealii::Utilities::MPI::gather(comm, local_error, 0))
      if (error.empty())
        error = e;
    on_root(comm, [&]() {
      for (const auto &path : paths)
        {
          std::error_code ec;
          if (error.empty())
            {
              std::filesystem::rename(path + ".tmp", path, ec);
              if (ec)
                error = "cannot write file '" + path + "': " + ec.message();
            }
          if (!error.empty())
            std::filesystem::remove(path + ".tmp", ec);
        }
      if (!error.empty())
        throw std::runtime_error(error);
    });
  }
} // namespace clbc::io
