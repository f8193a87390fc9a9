# Each test area registers its executables in a fragment tests/cmake.d/<area>.cmake, using
# pulvis_add_test(NAME ... SOURCES ... LIBS ... LABELS unit|verification|regression).
file(GLOB PULVIS_TEST_FRAGMENTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake.d/*.cmake)
foreach(fragment ${PULVIS_TEST_FRAGMENTS})
  include(${fragment})
endforeach()
if(PULVIS_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
