# apps: the composition root.  caisson-sim reads a scene, builds only what it needs, runs it.
file(GLOB caisson_scene_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene_types/*.cc)
add_library(caisson_app STATIC prm_binding.cc scene.cc scenes.cc run.cc run_checks.cc
            plot_launcher.cc ${caisson_scene_sources})
add_library(caisson-sim::app ALIAS caisson_app)
set_target_properties(caisson_app PROPERTIES EXPORT_NAME app)
# The caisson's records are sums over a whole run that the tests compare to the last digit:
# their fused multiply-adds are written out (std::fma), and the compiler adds none of its own,
# so that the results do not depend on what the optimiser inlines or vectorises.
set_source_files_properties(scene_types/caisson.cc scene_types/caisson_record.cc
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(caisson_app PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CAISSON_INSTALL_INCLUDEDIR}>)
target_link_libraries(caisson_app PUBLIC caisson_coupling caisson_sph caisson_common caisson_dealii
                      PRIVATE $<BUILD_INTERFACE:caisson_warnings>)
# The plot scripts: next to an installed program in ../share/caisson-sim/scripts (the path from
# the install's bin/ to its scripts), else in this source tree (the build tree's program).
file(RELATIVE_PATH caisson_scripts_from_bin ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${CAISSON_INSTALL_DATADIR}/scripts)
set(CAISSON_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python interpreter of the plot scripts (needs matplotlib); python3 from PATH if absent")
set_source_files_properties(plot_launcher.cc PROPERTIES COMPILE_DEFINITIONS
  "CAISSON_SCRIPTS_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/scripts\";CAISSON_SCRIPTS_FROM_BIN=\"${caisson_scripts_from_bin}\";CAISSON_PYTHON=\"${CAISSON_PYTHON}\"")

add_executable(caisson-sim main.cc)
target_link_libraries(caisson-sim PRIVATE caisson_app caisson_warnings)
set_target_properties(caisson-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The study tool (error against run time) is a Python script next to the scenes.
configure_file(scripts/caisson-study ${PROJECT_BINARY_DIR}/caisson-study COPYONLY)
