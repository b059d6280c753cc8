# The input test corpus (label "input"): every case of cases.txt is one ctest, input:<name>,
# run by run_cases.py (expected exit code, message fragment, nothing written for a refused
# input).  The restart cases continue a small fixture run (input:fixture_run, ~3 s).
set(CAISSON_INPUT_CASES ${CMAKE_CURRENT_SOURCE_DIR}/cases.txt)
set(CAISSON_INPUT_RUNNER ${CMAKE_CURRENT_SOURCE_DIR}/run_cases.py)
set(CAISSON_INPUT_OUT ${PROJECT_BINARY_DIR}/test-runs/input)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CAISSON_INPUT_CASES}
                                                               ${CAISSON_INPUT_RUNNER})
execute_process(COMMAND ${CAISSON_PYTHON} ${CAISSON_INPUT_RUNNER} ${CAISSON_INPUT_CASES} --list
                OUTPUT_VARIABLE listing RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "tests/input: cannot list the cases of cases.txt: ${err}")
endif()

set(runner ${CAISSON_PYTHON} ${CAISSON_INPUT_RUNNER} ${CAISSON_INPUT_CASES}
    --sim $<TARGET_FILE:caisson-sim> --scenes ${PROJECT_SOURCE_DIR}/apps/scenes
    --data ${CMAKE_CURRENT_SOURCE_DIR}/data --run ${CAISSON_INPUT_OUT}/fixture_run)
add_test(NAME input:fixture_run COMMAND ${runner} --make-run)
set_tests_properties(input:fixture_run PROPERTIES FIXTURES_SETUP input_run LABELS input
                                                  TIMEOUT 300
                                                  ENVIRONMENT "${CAISSON_TEST_ENVIRONMENT}")
string(REPLACE "\n" ";" lines "${listing}")
foreach(line IN LISTS lines)
  if(line STREQUAL "")
    continue()
  endif()
  separate_arguments(words UNIX_COMMAND "${line}")
  list(GET words 0 name)
  add_test(NAME input:${name}
           COMMAND ${runner} --case ${name} --work ${CAISSON_INPUT_OUT}/${name})
  set_tests_properties(input:${name} PROPERTIES LABELS input TIMEOUT 300
                                                ENVIRONMENT "${CAISSON_TEST_ENVIRONMENT}")
  list(LENGTH words n)
  if(n GREATER 1)
    set_tests_properties(input:${name} PROPERTIES FIXTURES_REQUIRED input_run)
  endif()
endforeach()
