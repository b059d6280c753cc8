# common: parameter contract, errors, JSON and CSV output.  No third-party dependencies.
add_library(caisson_common STATIC parameters.cc json.cc files.cc output_mesh.cc)
target_include_directories(caisson_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(caisson_common PRIVATE caisson_warnings)
