# Structure checks: the include direction of the code base (docs/developing.md) and the formatting.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME unit_layering COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/layering/check_layers.py)
set_tests_properties(unit_layering PROPERTIES LABELS unit TIMEOUT 60)
