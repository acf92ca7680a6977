// What io writes must be finite where it is defined: CsvSeries refuses a NaN
// or infinite cell (but NaN in a column that may be undefined, crack.csv's
// tip) and writes nothing; the summary writer refuses a NaN or infinite
// number (nlohmann::json would write it as null, the mark of an undefined
// value) naming its key. Both refusals reach every rank alike (Agreed), and
// agreed_error() picks the earliest key of the ranks that have an error.
// Run on 1 and on 2 ranks.
#include <clbc/io/csv_series.h>
#include <clbc/io/summary.h>
#include <clbc/utilities/agreed_error.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "test_files.h"

using namespace clbc;

namespace
{
  const MPI_Comm   comm         = MPI_COMM_WORLD;
  constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();
  constexpr double infinity     = std::numeric_limits<double>::infinity();

  bool
  is_root()
  {
    return test_files::is_root(comm);
  }

  // a directory of this test's own, the same name on every rank
  std::string
  directory(const std::string &name)
  {
    return test_files::directory("clbc_io_test_" + name, comm);
  }

  using test_files::content;

  using test_files::agreed_message;
} // namespace

TEST(CsvSeries, WritesUndefinedTipAsNan)
{
  const std::string d = directory("tip");
  io::CsvSeries     crack(d + "/crack.csv", {"time", "crack_area", "tip_x"});
  crack.add_row({0., 0., not_a_number});
  crack.add_row({1e-6, 2e-6, 0.25});
  EXPECT_EQ(agreed_message([&]() { crack.write(comm); }), "");
  if (is_root())
    EXPECT_EQ(content(d + "/crack.csv"),
              "time,crack_area,tip_x\n0,0,nan\n9.9999999999999995e-07,"
              "1.9999999999999999e-06,0.25\n");
}

TEST(CsvSeries, RefusesNanWhereDefined)
{
  const std::string d = directory("nan");
  io::CsvSeries     energy(d + "/energy.csv", {"time", "external_work"});
  energy.add_row({0., 0.});
  energy.write(comm);
  const std::string before = is_root() ? content(d + "/energy.csv") : "";
  energy.add_row({2e-6, not_a_number});
  const std::string m = agreed_message([&]() { energy.write(comm); });
  EXPECT_NE(m.find("energy.csv"), std::string::npos) << m;
  EXPECT_NE(m.find("'external_work' in row 2 (time = 2e-06) is NaN"),
            std::string::npos)
    << m;
  if (is_root()) // the earlier file stands, no temporary is left
    {
      EXPECT_EQ(content(d + "/energy.csv"), before);
      EXPECT_EQ(std::distance(std::filesystem::directory_iterator(d),
                              std::filesystem::directory_iterator()),
                1);
    }
}

TEST(CsvSeries, RefusesInfinityEvenWhereUndefinedIsAllowed)
{
  const std::string d = directory("inf");
  io::CsvSeries     crack(d + "/crack.csv", {"time", "tip_x"});
  crack.add_row({0., -infinity});
  const std::string m = agreed_message([&]() { crack.write(comm); });
  EXPECT_NE(m.find("'tip_x' in row 1 (time = 0) is infinite"),
            std::string::npos)
    << m;
  if (is_root())
    EXPECT_FALSE(std::filesystem::exists(d + "/crack.csv"));
}

TEST(Summary, FindsTheKeyOfANonFiniteValue)
{
  io::Json s;
  s["status"]                    = "completed";
  s["crack_initiation_time"]     = nullptr; // undefined: null, accepted
  s["traction_areas"]            = std::vector<double>{1e-4, infinity};
  s["timings_rank0"]["forces_s"] = 1.5;
  EXPECT_EQ(io::first_non_finite(s), "traction_areas/1");
  s["traction_areas"][1]         = 2e-4;
  s["timings_rank0"]["update_s"] = not_a_number;
  EXPECT_EQ(io::first_non_finite(s), "timings_rank0/update_s");

  const std::string d = directory("summary");
  const std::string path =
    d + "/summary_" +
    std::to_string(dealii::Utilities::MPI::this_mpi_process(comm)) + ".json";
  try
    {
      io::write_summary_file(path, s);
      ADD_FAILURE() << "a NaN was written";
    }
  catch (const std::runtime_error &e)
    {
      const std::string m = e.what();
      EXPECT_NE(m.find("'timings_rank0/update_s' is NaN"), std::string::npos)
        << m;
    }
  EXPECT_FALSE(std::filesystem::exists(path));

  io::null_non_finite(s);
  EXPECT_TRUE(s["timings_rank0"]["update_s"].is_null());
  EXPECT_EQ(io::first_non_finite(s), "");
  io::write_summary_file(path, s);
  EXPECT_TRUE(std::filesystem::exists(path));
}

TEST(AgreedError, EarliestKeyOfTheRanksWithAnError)
{
  const unsigned int rank  = dealii::Utilities::MPI::this_mpi_process(comm);
  const unsigned int n     = dealii::Utilities::MPI::n_mpi_processes(comm);
  const std::string  error = "rank " + std::to_string(rank);
  EXPECT_EQ(agreed_error(comm, ""), "");
  // every rank has one, the last rank the earliest key
  EXPECT_EQ(agreed_error(comm, error, double(n - rank)),
            "rank " + std::to_string(n - 1));
  // only the last rank has one: every rank throws its message
  const std::string m = agreed_message([&]() {
    throw_if_any<std::invalid_argument>(comm, rank == n - 1 ? error : "");
  });
  EXPECT_EQ(m, "rank " + std::to_string(n - 1));
}
