# common: parameter contract, errors, JSON and CSV output, the version.  No third-party
# dependencies.
# version.cc and version.h are generated at configure time (the project version and the git
# commit, top-level CMakeLists.txt); the header is installed with the others.
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in
               ${PROJECT_BINARY_DIR}/generated/common/version.h @ONLY)
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.cc.in
               ${PROJECT_BINARY_DIR}/generated/common/version.cc @ONLY)
add_library(caisson_common STATIC parameters.cc json.cc files.cc output_mesh.cc
            ${PROJECT_BINARY_DIR}/generated/common/version.cc)
add_library(caisson-sim::common ALIAS caisson_common)
set_target_properties(caisson_common PROPERTIES EXPORT_NAME common)
target_include_directories(caisson_common PUBLIC
                           $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
                           $<INSTALL_INTERFACE:${CAISSON_INSTALL_INCLUDEDIR}>)
target_link_libraries(caisson_common PUBLIC caisson_arch
                      PRIVATE $<BUILD_INTERFACE:caisson_warnings>)
