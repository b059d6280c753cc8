# Catch2 (v2) unit tests, mirrored on the libraries, and validation scenes run through ctest.
#
# Each test folder is one executable; a new test file in a folder is picked up automatically.
# Labels: "unit" for the Catch2 cases, "validation" for scene runs (tests/scenes/), "stability"
# for the stiff and extreme cases, "input" for the bad-input corpus (tests/input/), "install"
# for the installed package (tests/install/).
include(Catch)

# ctest runs tests side by side (-j): each test gets one OpenMP thread (and one TBB thread for
# deal.II), so that two tests never oversubscribe the cores.  OpenMP threads spinning against
# each other slowed the scene tests twenty- to three-hundred-fold on the 2-core CI machine.
set(CAISSON_TEST_ENVIRONMENT OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive DEAL_II_NUM_THREADS=1)

add_library(caisson_catch_main OBJECT main.cc)
target_link_libraries(caisson_catch_main PUBLIC Catch2::Catch2)

function(caisson_add_test_executable name folder)
  cmake_parse_arguments(ARG "OWN_MAIN" "" "LIBRARIES" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc)
  if(NOT sources)
    return()
  endif()
  if(ARG_OWN_MAIN)
    add_executable(${name} ${sources})
  else()
    add_executable(${name} ${sources} $<TARGET_OBJECTS:caisson_catch_main>)
  endif()
  target_link_libraries(${name} PRIVATE Catch2::Catch2 caisson_warnings ${ARG_LIBRARIES})
  target_compile_definitions(${name} PRIVATE
    CAISSON_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CAISSON_BINARY_DIR="${PROJECT_BINARY_DIR}")
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES LABELS unit
                       ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
endfunction()

caisson_add_test_executable(test_common common LIBRARIES caisson_common)
caisson_add_test_executable(test_sph sph LIBRARIES caisson_sph)
caisson_add_test_executable(test_fem fem OWN_MAIN LIBRARIES caisson_fem)
caisson_add_test_executable(test_coupling coupling OWN_MAIN LIBRARIES caisson_coupling caisson_app)

# The FE classes under MPI (issue 5): every test_fem case is collective and runs on two
# processes (a parallel::distributed triangulation splits the wall between them).
find_package(MPI COMPONENTS CXX)
if(MPIEXEC_EXECUTABLE AND TARGET test_fem)
  set(CAISSON_MPIEXEC_FLAGS)
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE mpi_version
                  ERROR_QUIET)
  if(mpi_version MATCHES "Open MPI|OpenRTE")
    set(CAISSON_MPIEXEC_FLAGS --allow-run-as-root --oversubscribe)
  endif()
  add_test(NAME test_fem:mpirun_np2
           COMMAND ${MPIEXEC_EXECUTABLE} ${CAISSON_MPIEXEC_FLAGS} ${MPIEXEC_NUMPROC_FLAG} 2
                   $<TARGET_FILE:test_fem>)
  set_tests_properties(test_fem:mpirun_np2 PROPERTIES LABELS unit TIMEOUT 300
                                                      ENVIRONMENT "${CAISSON_TEST_ENVIRONMENT}")
endif()

set(CAISSON_PYTHON /usr/bin/python3)

# No function body in common/, sph/, fem/, coupling/ and apps/ is longer than 150 lines
# (issue 17; scripts/function_lengths.py lists the ones that are).
add_test(NAME function_lengths
         COMMAND ${CAISSON_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/function_lengths.py
                 --max-lines 150)
set_tests_properties(function_lengths PROPERTIES LABELS unit TIMEOUT 60)

# Validation scenes and command-line checks (each adds its own ctest entries with labels).
add_subdirectory(scenes)
# The input corpus (label "input": one data file, cases.txt, read by one script).
add_subdirectory(input)
# The installed package: install, build a program against it, run it (label "install").
add_subdirectory(install)
