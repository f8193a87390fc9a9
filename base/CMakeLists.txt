add_library(pulvis_base scene_node.cpp log.cpp csv_table.cpp output_file.cpp)
add_library(pulvis::base ALIAS pulvis_base)
target_include_directories(pulvis_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pulvis_base PUBLIC fmt::fmt yaml-cpp)
# The version has one home, project() in the top CMakeLists.txt; base/version.hpp exposes it.
target_compile_definitions(pulvis_base PUBLIC PULVIS_VERSION="${PROJECT_VERSION}")
