# Benchmarks: not tests (no CTest registration), run by hand through their driver scripts.
add_executable(bench_dense_bed ${CMAKE_CURRENT_SOURCE_DIR}/dense_bed.cpp)
target_link_libraries(bench_dense_bed PRIVATE pulvis::dem)
set_target_properties(bench_dense_bed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_executable(bench_clump_bed ${CMAKE_CURRENT_SOURCE_DIR}/clump_bed.cpp)
target_link_libraries(bench_clump_bed PRIVATE pulvis::dem)
set_target_properties(bench_clump_bed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
