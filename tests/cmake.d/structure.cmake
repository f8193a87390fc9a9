# Structure checks: the include direction of the code base (docs/developing.md), and the contact
# registry with what it generates (and documents).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME unit_layering COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/layering/check_layers.py)
set_tests_properties(unit_layering PROPERTIES LABELS unit TIMEOUT 60)
pulvis_add_test(NAME unit_registry SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_registry.cpp
                LIBS pulvis::dem LABELS unit)
