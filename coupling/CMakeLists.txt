# coupling: the structure interface (rigid body | FE caisson), the force and displacement maps
# between particles and FE boundary quadrature points, and the coupled time loop.
file(GLOB caisson_coupling_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(caisson_coupling STATIC ${caisson_coupling_sources})
add_library(caisson-sim::coupling ALIAS caisson_coupling)
set_target_properties(caisson_coupling PROPERTIES EXPORT_NAME coupling)
target_link_libraries(caisson_coupling PUBLIC caisson_sph caisson_fem caisson_common
                      PRIVATE $<BUILD_INTERFACE:caisson_warnings>)
