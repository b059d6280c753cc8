#pragma once
/// @file
/// Building blocks of scenes with a deal.II structure.

#include <memory>

#include <deal.II/base/mpi.h>

namespace caisson::app {

/// Starts MPI (and with it p4est and Trilinos) for a scene's deal.II objects, with at most
/// `max_threads` TBB threads, unless MPI is already running.  Returns the guard that finalises
/// MPI when destroyed (null if MPI was already up): keep it until the last deal.II object is gone.
std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> start_mpi(unsigned int max_threads);

} // namespace caisson::app
