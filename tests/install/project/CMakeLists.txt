# A research extension outside the caisson-sim tree, built against the installed package
# (tests/install/check_install.cmake configures it with CMAKE_PREFIX_PATH = the prefix).  It
# links caisson-sim::sph (with common); the deal.II targets (fem, coupling, app) are imported
# and checked, not linked: a link against deal.II and Trilinos alone takes a minute or more.
cmake_minimum_required(VERSION 3.18)
project(caisson_extension LANGUAGES CXX)
find_package(caisson-sim 0.1 REQUIRED)
foreach(target common sph fem coupling app)
  if(NOT TARGET caisson-sim::${target})
    message(FATAL_ERROR "find_package(caisson-sim) did not define caisson-sim::${target}")
  endif()
endforeach()
add_executable(extension main.cc)
target_link_libraries(extension PRIVATE caisson-sim::sph)
message(STATUS "caisson-sim scenes: ${caisson-sim_SCENES_DIR}")
