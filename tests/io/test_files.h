// For the io tests (test_finite_output.cc, test_csv_series.cc): a directory
// of a test's own, the same on every rank, a file's content, and the message
// of an error all ranks agree on.
#ifndef clbc_tests_io_test_files_h
#define clbc_tests_io_test_files_h

#include <clbc/utilities/agreed_error.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace test_files
{
  inline bool
  is_root(const MPI_Comm comm)
  {
    return dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  }

  /// the directory `name` under the temporary directory, emptied on rank 0
  /// before every rank goes on
  inline std::string
  directory(const std::string &name, const MPI_Comm comm)
  {
    const std::string d =
      (std::filesystem::temp_directory_path() / name).string();
    if (is_root(comm))
      {
        std::filesystem::remove_all(d);
        std::filesystem::create_directories(d);
      }
    MPI_Barrier(comm);
    return d;
  }

  inline std::string
  content(const std::string &path)
  {
    std::ifstream     in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /// the message of the Agreed exception `f` throws on every rank, "" if none
  template <typename F>
  std::string
  agreed_message(F &&f)
  {
    try
      {
        f();
      }
    catch (const std::exception &e)
      {
        EXPECT_NE(dynamic_cast<const clbc::AgreedError *>(&e), nullptr)
          << e.what();
        return e.what();
      }
    return "";
  }
} // namespace test_files

#endif
