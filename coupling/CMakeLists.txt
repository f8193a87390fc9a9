# The coupling layer: whole-scene reading, the run driver and the `pulvis` program. Later it also
# couples the DEM with the FEM substrate; it is the only library that sees both.
find_package(nlohmann_json REQUIRED)
add_library(pulvis_coupling scene.cpp series.cpp run.cpp check.cpp)
add_library(pulvis::coupling ALIAS pulvis_coupling)
target_link_libraries(pulvis_coupling PUBLIC pulvis::dem PRIVATE nlohmann_json::nlohmann_json)
if(TARGET pulvis_fem)
  target_sources(pulvis_coupling PRIVATE plate_exchange.cpp stability.cpp)
  target_link_libraries(pulvis_coupling PUBLIC pulvis::fem)
  target_compile_definitions(pulvis_coupling PUBLIC PULVIS_HAVE_DEALII)
endif()

add_executable(pulvis main.cpp)
target_link_libraries(pulvis PRIVATE pulvis::coupling CLI11::CLI11)
set_target_properties(pulvis PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
