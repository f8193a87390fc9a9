pulvis_add_test(NAME unit_restitution SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_restitution.cpp
                LIBS pulvis::dem LABELS unit)
