// utilities::gather_arrays and all_gather_arrays against the arrays each
// rank is known to hold: joined in rank order, of any length (none too),
// on the root only or on every rank.
#include <clbc/utilities/gather_arrays.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace
{
  // rank r holds r + 1 values 1000 r + k, but rank 1 none
  template <class T>
  std::vector<T>
  held_by(const int r)
  {
    std::vector<T> v;
    if (r != 1)
      for (int k = 0; k <= r; ++k)
        v.push_back(static_cast<T>(1000 * r + k) + (T(1) / T(2)) * (k % 2));
    return v;
  }

  template <class T>
  std::vector<T>
  joined(const int n_ranks)
  {
    std::vector<T> all;
    for (int r = 0; r < n_ranks; ++r)
      for (const T x : held_by<T>(r))
        all.push_back(x);
    return all;
  }
} // namespace

TEST(GatherArrays, JoinedInRankOrder)
{
  const MPI_Comm comm = MPI_COMM_WORLD;
  int            n_ranks, rank;
  MPI_Comm_size(comm, &n_ranks);
  MPI_Comm_rank(comm, &rank);
  for (int root = 0; root < n_ranks; ++root)
    {
      const auto d = clbc::utilities::gather_arrays(comm, held_by<double>(rank), root);
      const auto k =
        clbc::utilities::gather_arrays(comm, held_by<std::uint64_t>(rank), root);
      if (rank == root)
        {
          EXPECT_EQ(d, joined<double>(n_ranks));
          EXPECT_EQ(k, joined<std::uint64_t>(n_ranks));
        }
      else
        {
          EXPECT_TRUE(d.empty());
          EXPECT_TRUE(k.empty());
        }
    }
  std::size_t mine_at = 0;
  EXPECT_EQ(clbc::utilities::all_gather_arrays(comm,
                                               held_by<double>(rank),
                                               &mine_at),
            joined<double>(n_ranks));
  // where this rank's array begins: after the arrays of the ranks before it
  EXPECT_EQ(mine_at, joined<double>(rank).size());
  // none anywhere
  EXPECT_TRUE(
    clbc::utilities::all_gather_arrays(comm, std::vector<double>()).empty());
}
