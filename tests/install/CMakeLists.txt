# The installed package (label "install"): `cmake --install` into a fresh prefix, a program
# outside this tree configured, built and run against it through find_package(caisson-sim)
# (tests/install/project, linking caisson-sim::sph), and the installed caisson-sim asked for its version and the plot
# scripts it finds (those of the prefix).
add_test(NAME install:package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/test-runs/install
                 -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DEXPECTED_VERSION=${PROJECT_VERSION}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(install:package PROPERTIES LABELS install TIMEOUT 600
                                                ENVIRONMENT "${CAISSON_TEST_ENVIRONMENT}")
