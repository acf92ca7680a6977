// The main() of the GoogleTest programs that use deal.II and MPI (run on 1
// and on 2 ranks): every rank runs every test, and the program fails when a
// test failed on any rank.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  // a failed assertion on one rank can leave the other waiting in a
  // collective: the ctest timeout ends such a run as a failure
  const int failed = RUN_ALL_TESTS();
  return dealii::Utilities::MPI::max(failed, MPI_COMM_WORLD);
}
