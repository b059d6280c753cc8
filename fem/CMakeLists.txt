# fem: the deal.II finite-element structure (linear elasticity, plane strain).  Knows nothing of
# SPH.  Sources are picked up from this folder.
file(GLOB caisson_fem_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(caisson_fem_sources)
  add_library(caisson_fem STATIC ${caisson_fem_sources})
  target_link_libraries(caisson_fem PUBLIC caisson_common caisson_dealii PRIVATE caisson_warnings)
else()
  add_library(caisson_fem INTERFACE)
  target_link_libraries(caisson_fem INTERFACE caisson_common caisson_dealii)
endif()
