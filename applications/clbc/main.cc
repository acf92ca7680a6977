// clbc: correlated lattice bond cell simulation of brittle solids.
#include <clbc/app/driver.h>

#include <deal.II/base/mpi.h>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return clbc::app::run(argc, argv);
}
