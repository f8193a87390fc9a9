# Verification of the coupled DEM-FEM thermal exchange (coupling/plate_exchange.hpp,
# coupling/stability.hpp), added only when the substrate model is built (deal.II found). Each
# binary has its own main(): fem::ParallelSession initialises MPI and PETSc before the tests.
if(TARGET pulvis_fem)
  function(pulvis_add_coupling_test name source timeout)
    add_executable(${name} ${source})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    target_link_libraries(${name} PRIVATE pulvis::app GTest::gtest)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS verification TIMEOUT ${timeout}
                         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  endfunction()

  pulvis_add_coupling_test(verification_coupled_sphere
                           ${CMAKE_CURRENT_SOURCE_DIR}/coupling/test_coupled_sphere.cpp 120)
  pulvis_add_coupling_test(verification_coupled_cooling
                           ${CMAKE_CURRENT_SOURCE_DIR}/coupling/test_coupled_cooling.cpp 120)
  pulvis_add_coupling_test(verification_coupled_stability
                           ${CMAKE_CURRENT_SOURCE_DIR}/coupling/test_coupled_stability.cpp 120)
endif()

# The relaxation of the implicit iteration and the macro step need no substrate: in every build.
pulvis_add_test(NAME unit_acceleration SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_acceleration.cpp
                LIBS pulvis::coupling LABELS unit)
