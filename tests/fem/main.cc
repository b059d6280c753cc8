// The Catch2 main of test_fem: deal.II's MPI (and Trilinos) must be initialised before any
// structure is built, and finalised after the last one is gone.  Runs serially as
// `test_fem` and in parallel as `mpirun -np 2 test_fem` (every test is collective).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>

int main(int argc, char* argv[]) {
  // One thread per process: the machines are small and shared.
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return Catch::Session().run(argc, argv);
}
