# Tests of the deal.II substrate model (fem/), added only when deal.II was found (the pulvis_fem
# target exists). The MPI tests bring their own main() (MPI and PETSc initialisation) and are
# registered on 1 rank and, through mpirun, on 2 ranks.
if(TARGET pulvis_fem)
  function(pulvis_add_fem_test name source labels timeout own_main)
    add_executable(${name} ${source})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    if(own_main)
      target_link_libraries(${name} PRIVATE pulvis::fem GTest::gtest)
    else()
      target_link_libraries(${name} PRIVATE pulvis::fem GTest::gtest GTest::gtest_main)
    endif()
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout}
                         WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  endfunction()

  pulvis_add_fem_test(unit_fem_scene ${CMAKE_CURRENT_SOURCE_DIR}/fem/test_fem_scene.cpp unit 60 OFF)
  pulvis_add_fem_test(verification_fem_heat ${CMAKE_CURRENT_SOURCE_DIR}/fem/test_fem_heat.cpp
                      verification 300 ON)
  pulvis_add_fem_test(verification_fem_substrate
                      ${CMAKE_CURRENT_SOURCE_DIR}/fem/test_fem_substrate.cpp verification 300 ON)
  pulvis_add_fem_test(verification_fem_checkpoint
                      ${CMAKE_CURRENT_SOURCE_DIR}/fem/test_fem_checkpoint.cpp verification 300 ON)
  # The part grown above the plate (FE_Nothing cells activated layer by layer).
  pulvis_add_fem_test(verification_fem_growth ${CMAKE_CURRENT_SOURCE_DIR}/fem/test_fem_growth.cpp
                      verification 300 ON)

  find_program(PULVIS_MPIRUN NAMES mpirun mpiexec)
  if(PULVIS_MPIRUN)
    add_test(NAME verification_fem_substrate_np2
             COMMAND ${PULVIS_MPIRUN} -np 2 --oversubscribe --allow-run-as-root
                     $<TARGET_FILE:verification_fem_substrate>)
    set_tests_properties(verification_fem_substrate_np2 PROPERTIES LABELS verification
                         TIMEOUT 300 PROCESSORS 2 WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    # Restart on 2 ranks, and the field read across partitions (1-rank substrates on each rank).
    add_test(NAME verification_fem_checkpoint_np2
             COMMAND ${PULVIS_MPIRUN} -np 2 --oversubscribe --allow-run-as-root
                     $<TARGET_FILE:verification_fem_checkpoint>)
    set_tests_properties(verification_fem_checkpoint_np2 PROPERTIES LABELS verification
                         TIMEOUT 300 PROCESSORS 2 WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    # Growth on 2 ranks: the layers' vertices moved alike on every rank, the partition kept.
    add_test(NAME verification_fem_growth_np2
             COMMAND ${PULVIS_MPIRUN} -np 2 --oversubscribe --allow-run-as-root
                     $<TARGET_FILE:verification_fem_growth>)
    set_tests_properties(verification_fem_growth_np2 PROPERTIES LABELS verification
                         TIMEOUT 300 PROCESSORS 2 WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  else()
    message(STATUS "Pulvis: mpirun not found; the 2-rank substrate tests are not registered")
  endif()
endif()
