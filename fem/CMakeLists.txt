# fem: the deal.II finite-element structure (linear elasticity, plane strain).  Knows nothing of
# SPH.  Sources are picked up from this folder.
file(GLOB caisson_fem_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(caisson_fem STATIC ${caisson_fem_sources})
add_library(caisson-sim::fem ALIAS caisson_fem)
set_target_properties(caisson_fem PROPERTIES EXPORT_NAME fem)
target_link_libraries(caisson_fem PUBLIC caisson_common caisson_dealii
                      PRIVATE $<BUILD_INTERFACE:caisson_warnings>)
