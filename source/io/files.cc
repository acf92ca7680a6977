#include <clbc/io/files.h>
#include <clbc/utilities/agreed_error.h>

#include <deal.II/base/mpi.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace clbc::io
{
  void
  write_file_atomically(const std::string                         &path,
                        const std::function<void(std::ostream &)> &writer)
  {
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    {
      std::ofstream out(tmp);
      if (!out)
        throw std::runtime_error("cannot write file '" + path + "'");
      writer(out);
      out.flush();
      if (!out)
        {
          out.close();
          std::filesystem::remove(tmp);
          throw std::runtime_error("writing file '" + path +
                                   "' failed (disk full?)");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec)
      {
        std::filesystem::remove(tmp);
        throw std::runtime_error("cannot write file '" + path +
                                 "': " + ec.message());
      }
  }

  void
  on_root(MPI_Comm comm, const std::function<void()> &fn)
  {
    std::string error;
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      try
        {
          fn();
        }
      catch (const std::exception &e)
        {
          error = e.what();
          if (error.empty())
            error = "unknown error";
        }
    error = dealii::Utilities::MPI::broadcast(comm, error, 0);
    if (!error.empty())
      throw Agreed<std::runtime_error>(error);
  }

  void
  ensure_directory(const std::string &path, const std::string &entry)
  {
    std::error_code ec;
    std::filesystem::create_directories(path, ec);
    if (ec || !std::filesystem::is_directory(path))
      throw std::runtime_error("entry '" + entry + "' = '" + path +
                               "': cannot create the directory" +
                               (ec ? ": " + ec.message() : ""));
  }
} // namespace clbc::io
