# The particles' domain decomposition over MPI ranks (dem/parallel/): one binary with its own
# main() (MPI), run on 1 rank and through mpirun on 2, 3 and 4 (oversubscribed on two cores).
add_executable(verification_decomposition ${CMAKE_CURRENT_SOURCE_DIR}/parallel/test_decomposition.cpp)
set_target_properties(verification_decomposition PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                            ${CMAKE_BINARY_DIR}/tests)
target_link_libraries(verification_decomposition PRIVATE pulvis::dem GTest::gtest)
# Open MPI never frees what MPI_Init allocates (in components it unloads, so that a suppression
# cannot name them): the sanitizer build checks these tests for memory errors but not for leaks;
# the same engine code is leak-checked by the tests without MPI.
set(mpi_asan "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
add_test(NAME verification_decomposition COMMAND verification_decomposition)
set_tests_properties(verification_decomposition PROPERTIES LABELS verification TIMEOUT 300
                     ENVIRONMENT "${mpi_asan}")
find_program(PULVIS_MPIRUN NAMES mpirun mpiexec)
if(PULVIS_MPIRUN)
  foreach(np 2 3 4)
    add_test(NAME verification_decomposition_np${np}
             COMMAND ${PULVIS_MPIRUN} -np ${np} --oversubscribe --allow-run-as-root
                     $<TARGET_FILE:verification_decomposition>)
    set_tests_properties(verification_decomposition_np${np} PROPERTIES LABELS verification
                         TIMEOUT 600 PROCESSORS 2 ENVIRONMENT "${mpi_asan}")
  endforeach()
endif()
