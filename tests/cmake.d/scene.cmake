pulvis_add_test(NAME unit_scene SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_scene.cpp
                LIBS pulvis::coupling LABELS unit)
pulvis_add_test(NAME regression_settle SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/regression/test_settle.cpp
                LIBS pulvis::coupling LABELS regression TIMEOUT 600)
add_test(NAME cli_contract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_contract PROPERTIES LABELS unit TIMEOUT 120)
