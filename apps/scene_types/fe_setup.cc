#include "apps/scene_types/fe_setup.h"

#include <mpi.h>

namespace caisson::app {

std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> start_mpi(unsigned int max_threads) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised)
    return nullptr;
  static char name[] = "caisson-sim";
  static char* args[] = {name, nullptr};
  int argc = 1;
  char** argv = args;
  return std::make_unique<dealii::Utilities::MPI::MPI_InitFinalize>(argc, argv, max_threads);
}

} // namespace caisson::app
