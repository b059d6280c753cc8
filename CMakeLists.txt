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
# The instruction set is part of the libraries' interface: Eigen's fixed-size types change their
# alignment with it, so a program built against the installed package must use the same flag
# (caisson_arch carries it; caisson_common links it publicly).
add_library(caisson_arch INTERFACE)
if(CAISSON_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=native" CAISSON_HAS_MARCH_NATIVE)
  if(CAISSON_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
    target_compile_options(caisson_arch INTERFACE -march=native)
  endif()
endif()

# Warnings for our own targets (third-party headers are included as SYSTEM); never exported
# (libraries link it as $<BUILD_INTERFACE:caisson_warnings>).
add_library(caisson_warnings INTERFACE)
target_compile_options(caisson_warnings INTERFACE -Wall -Wextra -Wpedantic)

# Install layout (GNU): bin/, lib/, include/caisson-sim/, share/caisson-sim/{scenes,scripts},
# share/doc/caisson-sim/.
include(GNUInstallDirs)
set(CAISSON_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/caisson-sim)
set(CAISSON_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/caisson-sim)
set(CAISSON_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/caisson-sim)
set(CAISSON_INSTALL_DOCDIR ${CMAKE_INSTALL_DATAROOTDIR}/doc/caisson-sim)

# Version: the project's, and the git commit of the source tree at configure time ("unknown"
# outside a git checkout).  A new commit re-runs the configuration (the reflog is a configure
# dependency), so the commit a binary reports is the one it was built from.
set(CAISSON_GIT_COMMIT unknown)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --show-toplevel
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} RESULT_VARIABLE git_rc
                  OUTPUT_VARIABLE git_top OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(git_rc EQUAL 0)
    get_filename_component(git_top "${git_top}" REALPATH)
    get_filename_component(source_real "${PROJECT_SOURCE_DIR}" REALPATH)
  endif()
  if(git_rc EQUAL 0 AND git_top STREQUAL source_real)
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} RESULT_VARIABLE git_rc
                    OUTPUT_VARIABLE git_commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(git_rc EQUAL 0 AND git_commit)
      set(CAISSON_GIT_COMMIT ${git_commit})
    endif()
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --git-path logs/HEAD
                    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE git_log OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(git_log)
      get_filename_component(git_log "${git_log}" ABSOLUTE BASE_DIR ${PROJECT_SOURCE_DIR})
      if(EXISTS "${git_log}")
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${git_log}")
      endif()
    endif()
  endif()
endif()
message(STATUS "caisson-sim ${PROJECT_VERSION}, git commit ${CAISSON_GIT_COMMIT}")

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
add_library(caisson_hdf5 INTERFACE) # exported with the libraries (absolute paths)
target_include_directories(caisson_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(caisson_hdf5 INTERFACE ${HDF5_C_LIBRARIES} MPI::MPI_CXX)
target_compile_definitions(caisson_hdf5 INTERFACE ${HDF5_DEFINITIONS})

# deal.II: only fem/, coupling/ and apps/ see it.  We link the release library and keep our own
# compile flags (deal.II's DEAL_II_SETUP_TARGET would impose -O2 -g on everything).
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)
add_library(caisson_dealii INTERFACE)
target_include_directories(caisson_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(caisson_dealii INTERFACE ${DEAL_II_LIBRARIES_RELEASE} MPI::MPI_CXX)
target_compile_options(caisson_dealii INTERFACE -Wno-deprecated-declarations)
set_target_properties(caisson_hdf5 PROPERTIES EXPORT_NAME hdf5)
set_target_properties(caisson_dealii PROPERTIES EXPORT_NAME dealii)
set_target_properties(caisson_arch PROPERTIES EXPORT_NAME arch)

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

# ---------------------------------------------------------------------------------------------
# Installation and the CMake package (find_package(caisson-sim)): the libraries with their
# headers as caisson-sim::{common,sph,fem,coupling,app}, the programs, the scenes, the plot
# scripts (found by caisson-sim relative to its own location), the documentation.
# ---------------------------------------------------------------------------------------------
set(caisson_exported caisson_common caisson_sph caisson_fem caisson_coupling caisson_app
    caisson_arch caisson_hdf5 caisson_dealii)
install(TARGETS ${caisson_exported} EXPORT caisson-simTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CAISSON_INSTALL_INCLUDEDIR})
install(TARGETS caisson-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS apps/scripts/caisson-study DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(dir common sph fem coupling apps)
  install(DIRECTORY ${dir}/ DESTINATION ${CAISSON_INSTALL_INCLUDEDIR}/${dir}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/generated/common/version.h
        DESTINATION ${CAISSON_INSTALL_INCLUDEDIR}/common)
install(DIRECTORY apps/scenes/ DESTINATION ${CAISSON_INSTALL_DATADIR}/scenes
        FILES_MATCHING PATTERN "*.prm")
install(DIRECTORY apps/scripts/ DESTINATION ${CAISSON_INSTALL_DATADIR}/scripts
        FILES_MATCHING PATTERN "*.py")
install(DIRECTORY meshes/ DESTINATION ${CAISSON_INSTALL_DATADIR}/meshes)
install(FILES README.md LICENSE CHANGELOG.md DESTINATION ${CAISSON_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CAISSON_INSTALL_DOCDIR}/docs FILES_MATCHING PATTERN "*.md")

install(EXPORT caisson-simTargets NAMESPACE caisson-sim:: DESTINATION ${CAISSON_INSTALL_CMAKEDIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/caisson-simConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/caisson-simConfig.cmake
                              INSTALL_DESTINATION ${CAISSON_INSTALL_CMAKEDIR}
                              PATH_VARS CAISSON_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/caisson-simConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/caisson-simConfig.cmake
              ${PROJECT_BINARY_DIR}/caisson-simConfigVersion.cmake
        DESTINATION ${CAISSON_INSTALL_CMAKEDIR})
