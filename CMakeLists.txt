cmake_minimum_required(VERSION 3.18)
project(caisson_sim LANGUAGES CXX C VERSION 0.1.0)

# ---------------------------------------------------------------------------------------------
# Build type and flags.  Release by default; our own code builds clean with -Wall -Wextra.
# ---------------------------------------------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CAISSON_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(CAISSON_BUILD_TESTS "Build the Catch2 tests" ON)
option(CAISSON_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")
if(CAISSON_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=native" CAISSON_HAS_MARCH_NATIVE)
  if(CAISSON_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()

# Warnings for our own targets (third-party headers are included as SYSTEM).
add_library(caisson_warnings INTERFACE)
target_compile_options(caisson_warnings INTERFACE -Wall -Wextra -Wpedantic)

# ---------------------------------------------------------------------------------------------
# Dependencies (Debian packages; ./run.sh and ./test.sh install them).
# ---------------------------------------------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(MPI REQUIRED COMPONENTS C CXX)

# HDF5: the OpenMPI build, the one deal.II links, so that no binary mixes the serial and the
# MPI HDF5 libraries.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "HDF5 found at ${HDF5_INCLUDE_DIRS} is the serial build; install "
                      "libhdf5-openmpi-dev (deal.II links the OpenMPI build).")
endif()
add_library(caisson_hdf5 INTERFACE)
target_include_directories(caisson_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(caisson_hdf5 INTERFACE ${HDF5_C_LIBRARIES} MPI::MPI_C)
target_compile_definitions(caisson_hdf5 INTERFACE ${HDF5_DEFINITIONS})

# deal.II: only fem/, coupling/ and apps/ see it.  We link the release library and keep our own
# compile flags (deal.II's DEAL_II_SETUP_TARGET would impose -O2 -g on everything).
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)
add_library(caisson_dealii INTERFACE)
target_include_directories(caisson_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(caisson_dealii INTERFACE ${DEAL_II_LIBRARIES_RELEASE} MPI::MPI_CXX)
target_compile_options(caisson_dealii INTERFACE -Wno-deprecated-declarations)

if(CAISSON_BUILD_TESTS)
  find_package(Catch2 2.13 REQUIRED)
endif()

# ---------------------------------------------------------------------------------------------
# Libraries: dependency direction apps -> coupling -> {sph, fem} -> common.
# ---------------------------------------------------------------------------------------------
add_subdirectory(common)
add_subdirectory(sph)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(apps)

if(CAISSON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
