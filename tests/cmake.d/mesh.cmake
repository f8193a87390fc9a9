pulvis_add_test(NAME unit_stl_reader SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_stl_reader.cpp
                LIBS pulvis::dem LABELS unit)
pulvis_add_test(NAME verification_mesh_wall
                SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/verification/test_mesh_wall.cpp
                LIBS pulvis::dem LABELS verification)
