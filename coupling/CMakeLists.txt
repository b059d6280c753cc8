# coupling: the structure interface (rigid body | FE caisson), the force and displacement maps
# between particles and FE boundary quadrature points, and the coupled time loop.
file(GLOB caisson_coupling_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(caisson_coupling_sources)
  add_library(caisson_coupling STATIC ${caisson_coupling_sources})
  target_link_libraries(caisson_coupling PUBLIC caisson_sph caisson_fem caisson_common
                        PRIVATE caisson_warnings)
else()
  add_library(caisson_coupling INTERFACE)
  target_link_libraries(caisson_coupling INTERFACE caisson_sph caisson_fem caisson_common)
endif()
