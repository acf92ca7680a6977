// CsvSeries writes a series whole once and then appends: the rows added
// since the last write go to the end of the same file (its inode stays), the
// bytes those of a whole write of all rows. A restart (set_rows(), or a new
// series of the same path given the checkpoint's rows) writes it whole once,
// the later rows of the earlier run dropped, and appends after that. A file
// removed or changed behind the series' back is written whole again; an
// append that fails (here: the file size limit) is cut back to the rows
// before it, and the next write brings it up to date. Run on 1 and on 2
// ranks (rank 0 writes).
#include <clbc/io/csv_series.h>
#include <clbc/utilities/agreed_error.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/resource.h>
#include <sys/stat.h>

#include "test_files.h"

using namespace clbc;

namespace
{
  const MPI_Comm comm = MPI_COMM_WORLD;

  bool
  is_root()
  {
    return test_files::is_root(comm);
  }

  // a directory of this test's own, the same name on every rank
  std::string
  directory(const std::string &name)
  {
    return test_files::directory("clbc_csv_test_" + name, comm);
  }

  using test_files::content;

  ino_t
  inode(const std::string &path)
  {
    struct stat st;
    EXPECT_EQ(::stat(path.c_str(), &st), 0) << path;
    return st.st_ino;
  }

  const std::vector<std::string>         columns{"time", "kinetic", "tip_x"};
  const std::vector<std::vector<double>> rows{{0., 0., std::nan("")},
                                              {1e-7 / 3, 2.5e-3, 0.25},
                                              {2e-7 / 3, 1. / 3, -1e-300},
                                              {1e-7, 7., 0.5}};

  // the file a whole write of `n` of `rows` gives
  std::string
  expected(const std::string &d, const std::size_t n)
  {
    io::CsvSeries whole(d + "/whole_" + std::to_string(n) + ".csv", columns);
    whole.set_rows({rows.begin(), rows.begin() + n});
    whole.write(comm);
    return is_root() ? content(d + "/whole_" + std::to_string(n) + ".csv") : "";
  }

  using test_files::agreed_message;
} // namespace

TEST(CsvSeries, AppendsTheNewRows)
{
  const std::string d    = directory("append");
  const std::string path = d + "/energy.csv";
  io::CsvSeries     csv(path, columns);
  csv.add_row(rows[0]);
  csv.write(comm);
  if (is_root())
    {
      EXPECT_EQ(content(path), "time,kinetic,tip_x\n0,0,nan\n");
    }
  const ino_t first = is_root() ? inode(path) : 0;
  csv.add_row(rows[1]);
  csv.add_row(rows[2]);
  csv.write(comm);
  csv.write(comm); // nothing new: nothing written
  const std::string three = expected(d, 3);
  if (is_root())
    {
      EXPECT_EQ(content(path), three);
      EXPECT_EQ(content(path),
                "time,kinetic,tip_x\n0,0,nan\n3.3333333333333334e-08,"
                "0.0025000000000000001,0.25\n6.6666666666666668e-08,"
                "0.33333333333333331,-1e-300\n");
      EXPECT_EQ(inode(path), first); // appended, not replaced
    }
}

TEST(CsvSeries, RestartWritesWholeOnceThenAppends)
{
  const std::string d    = directory("restart");
  const std::string path = d + "/crack.csv";
  {
    // the earlier run: 3 rows on disk, the checkpoint was taken at row 2
    io::CsvSeries run(path, columns);
    for (unsigned int i = 0; i < 3; ++i)
      run.add_row(rows[i]);
    run.write(comm);
  }
  io::CsvSeries restarted(path, columns);
  restarted.set_rows({rows[0], rows[1]});
  restarted.write(comm);
  const std::string two = expected(d, 2);
  if (is_root())
    {
      EXPECT_EQ(content(path), two);
    }
  const ino_t rewritten = is_root() ? inode(path) : 0;
  restarted.add_row(rows[2]);
  restarted.add_row(rows[3]);
  restarted.write(comm);
  const std::string four = expected(d, 4);
  if (is_root())
    {
      EXPECT_EQ(content(path), four);
      EXPECT_EQ(inode(path), rewritten);
    }

  // set_rows() on a series that wrote more rows cuts the file back
  restarted.set_rows({rows[0]});
  restarted.write(comm);
  const std::string one = expected(d, 1);
  if (is_root())
    {
      EXPECT_EQ(content(path), one);
    }
}

TEST(CsvSeries, WritesWholeWhenTheFileChanged)
{
  const std::string d    = directory("changed");
  const std::string path = d + "/probes.csv";
  io::CsvSeries     csv(path, columns);
  csv.add_row(rows[0]);
  csv.write(comm);
  if (is_root())
    {
      std::filesystem::remove(path);
    }
  csv.add_row(rows[1]);
  csv.write(comm);
  const std::string two = expected(d, 2);
  if (is_root())
    {
      EXPECT_EQ(content(path), two);
      std::ofstream(path, std::ios::app) << "1,2"; // another writer's half row
    }
  csv.add_row(rows[2]);
  csv.write(comm);
  const std::string three = expected(d, 3);
  if (is_root())
    {
      EXPECT_EQ(content(path), three);
    }
}

TEST(CsvSeries, CutsAFailedAppendBack)
{
  const std::string d    = directory("failed");
  const std::string path = d + "/energy.csv";
  io::CsvSeries     csv(path, columns);
  csv.add_row(rows[0]);
  csv.add_row(rows[1]);
  csv.write(comm);
  const std::string before = is_root() ? content(path) : "";
  // room for a part of the next row only: the append fails half-way (EFBIG)
  struct rlimit old_limit;
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  if (is_root())
    {
      struct rlimit limit = old_limit;
      limit.rlim_cur      = before.size() + 10;
      ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
    }
  csv.add_row(rows[2]);
  const std::string m = agreed_message([&]() { csv.write(comm); });
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old_limit), 0);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(m.find("writing file '" + path + "' failed"), std::string::npos)
    << m;
  if (is_root())
    {
      EXPECT_EQ(content(path), before); // no half row
      csv.add_row(rows[3]);
    }
  csv.write(comm);
  const std::string four = expected(d, 4);
  if (is_root())
    {
      EXPECT_EQ(content(path), four);
    }
}
