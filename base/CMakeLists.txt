add_library(pulvis_base scene_node.cpp log.cpp)
add_library(pulvis::base ALIAS pulvis_base)
target_include_directories(pulvis_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pulvis_base PUBLIC fmt::fmt yaml-cpp)
