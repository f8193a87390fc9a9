pulvis_add_test(NAME unit_insertion SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_insertion.cpp
                LIBS pulvis::dem LABELS unit)
pulvis_add_test(NAME unit_wall_motion SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_wall_motion.cpp
                LIBS pulvis::dem LABELS unit)
pulvis_add_test(NAME unit_pair_kernel SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_pair_kernel.cpp
                LIBS pulvis::dem LABELS unit)
# The reference loop must round like the kernel, which is built without FMA contraction (matters
# with PULVIS_NATIVE, where GCC would otherwise fuse multiply-adds in the reference only).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/unit/test_pair_kernel.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off")
pulvis_add_test(NAME unit_overlap_limit SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_overlap_limit.cpp
                LIBS pulvis::dem LABELS unit)
pulvis_add_test(NAME unit_overlap_core SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_overlap_core.cpp
                LIBS pulvis::dem LABELS unit verification)
pulvis_add_test(NAME unit_cube_root SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_cube_root.cpp
                LIBS pulvis::dem LABELS unit)
pulvis_add_test(NAME unit_packing SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_packing.cpp
                LIBS pulvis::dem LABELS unit)
pulvis_add_test(NAME unit_clump_insertion SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_clump_insertion.cpp
                LIBS pulvis::dem LABELS unit)
pulvis_add_test(NAME unit_layer_analysis
                SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_layer_analysis.cpp
                LIBS pulvis::dem LABELS unit verification)
pulvis_add_test(NAME unit_neighbor_list SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_neighbor_list.cpp
                LIBS pulvis::dem LABELS unit)
