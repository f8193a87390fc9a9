# The particles' domain decomposition over MPI ranks (dem/parallel/): one binary with its own
# main() (MPI), run on 1 rank and through mpirun on 2, 3 and 4 (oversubscribed on two cores).
add_executable(verification_decomposition ${CMAKE_CURRENT_SOURCE_DIR}/parallel/test_decomposition.cpp)
set_target_properties(verification_decomposition PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                            ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(verification_decomposition PRIVATE pulvis::dem GTest::gtest)
add_test(NAME verification_decomposition COMMAND verification_decomposition)
set_tests_properties(verification_decomposition PROPERTIES LABELS verification TIMEOUT 300)
find_program(PULVIS_MPIRUN NAMES mpirun mpiexec)
if(PULVIS_MPIRUN)
  foreach(np 2 3 4)
    add_test(NAME verification_decomposition_np${np}
             COMMAND ${PULVIS_MPIRUN} -np ${np} --oversubscribe --allow-run-as-root
                     $<TARGET_FILE:verification_decomposition>)
    set_tests_properties(verification_decomposition_np${np} PROPERTIES LABELS verification
                         TIMEOUT 600 PROCESSORS 2)
  endforeach()
endif()
