// The Catch2 main of test_coupling: the FE structure tests (coupling/structure.h, FemStructure)
// need deal.II's MPI (and Trilinos) initialised before any structure is built and finalised
// after the last one is gone.  The tests run serially.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <deal.II/base/mpi.h>

int main(int argc, char* argv[]) {
  // One thread per process: the machines are small and shared.
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  return Catch::Session().run(argc, argv);
}
