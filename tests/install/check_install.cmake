# cmake -DBUILD_DIR=... -DWORK_DIR=... -DPROJECT_DIR=... -P check_install.cmake
# Installs the build into WORK_DIR/prefix, builds PROJECT_DIR against it and runs the result.
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "FAIL: ${what} (exit ${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run_step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

foreach(f bin/caisson-sim bin/caisson-study include/caisson-sim/common/parameters.h
          include/caisson-sim/common/version.h include/caisson-sim/sph/core/particles.h
          include/caisson-sim/coupling/coupled_step.h include/caisson-sim/fem/elastic_structure.h
          include/caisson-sim/apps/scene.h share/caisson-sim/scenes/caisson.prm
          share/caisson-sim/scripts/plot_caisson.py share/caisson-sim/scripts/plot_common.py
          share/doc/caisson-sim/LICENSE share/doc/caisson-sim/CHANGELOG.md
          lib/cmake/caisson-sim/caisson-simConfig.cmake
          lib/cmake/caisson-sim/caisson-simConfigVersion.cmake
          lib/cmake/caisson-sim/caisson-simTargets.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "FAIL: the install lacks ${f}")
  endif()
endforeach()
foreach(lib common sph fem coupling app)
  if(NOT EXISTS ${prefix}/lib/libcaisson_${lib}.a)
    message(FATAL_ERROR "FAIL: the install lacks lib/libcaisson_${lib}.a")
  endif()
endforeach()

set(configure ${CMAKE_COMMAND} -S ${PROJECT_DIR} -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
if(CXX_LAUNCHER)
  list(APPEND configure -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER})
endif()
run_step("configure the extension" ${configure})
run_step("build the extension" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run_step("run the extension" ${WORK_DIR}/build/extension)
message(STATUS "${step_output}")
if(NOT step_output MATCHES "caisson-sim ${EXPECTED_VERSION} \\(git commit"
   OR NOT step_output MATCHES "refused: Parameter .Time/min_dt.")
  message(FATAL_ERROR "FAIL: unexpected output of the extension:\n${step_output}")
endif()

run_step("the installed caisson-sim --version" ${prefix}/bin/caisson-sim --version)
message(STATUS "${step_output}")
string(FIND "${step_output}" "plot scripts: ${prefix}/share/caisson-sim/scripts" found)
if(found EQUAL -1)
  message(FATAL_ERROR "FAIL: the installed caisson-sim does not use the installed plot scripts:\n"
                      "${step_output}")
endif()
message(STATUS "PASS")
