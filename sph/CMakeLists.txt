# sph: particles and their physics.  Knows nothing of deal.II: depends on Eigen, OpenMP and the
# (OpenMPI build of) HDF5 for particle output.
file(GLOB_RECURSE caisson_sph_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(caisson_sph STATIC ${caisson_sph_sources})
target_link_libraries(caisson_sph PUBLIC caisson_common Eigen3::Eigen OpenMP::OpenMP_CXX
                      caisson_hdf5 PRIVATE caisson_warnings)
