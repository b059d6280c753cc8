# sph: particles and their physics.  Knows nothing of deal.II: depends on Eigen, OpenMP and the
# (OpenMPI build of) HDF5 for particle output.
file(GLOB_RECURSE caisson_sph_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(caisson_sph STATIC ${caisson_sph_sources})
add_library(caisson-sim::sph ALIAS caisson_sph)
set_target_properties(caisson_sph PROPERTIES EXPORT_NAME sph)
target_link_libraries(caisson_sph PUBLIC caisson_common Eigen3::Eigen OpenMP::OpenMP_CXX
                      caisson_hdf5 PRIVATE $<BUILD_INTERFACE:caisson_warnings>)
