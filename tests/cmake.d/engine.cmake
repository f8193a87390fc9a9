pulvis_add_test(NAME unit_insertion SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_insertion.cpp
                LIBS pulvis::dem LABELS unit)
pulvis_add_test(NAME unit_wall_motion SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_wall_motion.cpp
                LIBS pulvis::dem LABELS unit)
pulvis_add_test(NAME unit_pair_kernel SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_pair_kernel.cpp
                LIBS pulvis::dem LABELS unit)
