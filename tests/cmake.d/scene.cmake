pulvis_add_test(NAME unit_scene SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_scene.cpp
                LIBS pulvis::app LABELS unit)
pulvis_add_test(NAME regression_settle SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/regression/test_settle.cpp
                LIBS pulvis::app LABELS regression TIMEOUT 600)
add_test(NAME cli_contract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_contract PROPERTIES LABELS unit TIMEOUT 120)
add_test(NAME regression_extreme_cohesion
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_extreme_cohesion.sh $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR})
set_tests_properties(regression_extreme_cohesion PROPERTIES LABELS "extreme;regression" TIMEOUT 600)
if(TARGET pulvis_fem)
  # Own main(): MPI and PETSc are initialised for the substrate before the tests run.
  add_executable(regression_coupled ${CMAKE_CURRENT_SOURCE_DIR}/regression/test_coupled.cpp)
  set_target_properties(regression_coupled PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(regression_coupled PRIVATE pulvis::app GTest::gtest)
  add_test(NAME regression_coupled COMMAND regression_coupled)
  set_tests_properties(regression_coupled PROPERTIES LABELS regression TIMEOUT 300
                       WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  # The same coupled run on 2 MPI ranks (particles replicated, substrate distributed; rank 0
  # writes): the ledger closes and the exchange stays conservative.
  find_program(PULVIS_MPIRUN NAMES mpirun mpiexec)
  if(PULVIS_MPIRUN)
    add_test(NAME regression_coupled_np2
             COMMAND ${PULVIS_MPIRUN} -np 2 --oversubscribe --allow-run-as-root
                     $<TARGET_FILE:regression_coupled>)
    set_tests_properties(regression_coupled_np2 PROPERTIES LABELS regression TIMEOUT 300
                         PROCESSORS 2 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    # `mpirun -np 2 pulvis run`: the particles spread over the ranks, the output as on 1 rank.
    add_test(NAME regression_decomposed_run
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_decomposed_run.sh
                     $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR} ${PULVIS_MPIRUN})
    set_tests_properties(regression_decomposed_run PROPERTIES LABELS regression TIMEOUT 600
                         PROCESSORS 2)
    # The clump case's blade passage at its shipped step, on two ranks, to its end (label long:
    # 1.5-4 min in Release, left out of the sanitizer build's run).
    add_test(NAME regression_clump_blade_pass
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_clump_blade_pass.sh
                     $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR} ${PULVIS_MPIRUN})
    set_tests_properties(regression_clump_blade_pass PROPERTIES LABELS "regression;long"
                         TIMEOUT 900 PROCESSORS 2)
  endif()
endif()
# Every shipped scene's dashpots stop a contact without reversing it (the clump case's stop at
# 6557b5e); the clump case without the damping limit is reported as diverging.
add_test(NAME regression_dashpots
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_dashpots.sh $<TARGET_FILE:pulvis>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(regression_dashpots PROPERTIES LABELS regression TIMEOUT 1800) # sanitizers: ~10x
# A build of three layers: spheres, clumps, a restart at a layer boundary, two ranks, coupled.
add_test(NAME regression_build
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_build.sh $<TARGET_FILE:pulvis>
                 ${CMAKE_SOURCE_DIR} ${PULVIS_MPIRUN})
set_tests_properties(regression_build PROPERTIES LABELS regression TIMEOUT 1800 PROCESSORS 2)
if(PULVIS_SANITIZE) # ~10x slower there (615 s in full): one restart and one two-rank run
  set_tests_properties(regression_build PROPERTIES ENVIRONMENT PULVIS_TEST_SHORT=1)
endif()
# The static stop waits for rest: two spheres closing below its threshold go on to time.end.
add_test(NAME robustness_static_rule
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_static.sh $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR})
set_tests_properties(robustness_static_rule PROPERTIES LABELS "robustness;regression" TIMEOUT 300)
add_test(NAME regression_layer_analysis
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_analysis.sh $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR})
set_tests_properties(regression_layer_analysis PROPERTIES LABELS "regression;verification" TIMEOUT 300)
if(TARGET pulvis_fem)
  set_tests_properties(regression_layer_analysis PROPERTIES ENVIRONMENT PULVIS_SUBSTRATE=1)
endif()
add_test(NAME regression_sweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep.sh $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR})
set_tests_properties(regression_sweep PROPERTIES LABELS regression TIMEOUT 300 PROCESSORS 2)
if(TARGET pulvis_fem) # MPI (the sweep's ranks) comes with the substrate's build
  set_tests_properties(regression_sweep PROPERTIES ENVIRONMENT PULVIS_MPI=1)
endif()
pulvis_add_test(NAME unit_study SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_study.cpp
                LIBS pulvis::app LABELS unit)
if(TARGET pulvis_fem) # the studies' scenes have substrates
  # Label `studies` only: the default test run has it, the sanitizer build (no deal.II) not.
  add_test(NAME regression_studies
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_studies.sh $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR})
  set_tests_properties(regression_studies PROPERTIES LABELS studies TIMEOUT 900 PROCESSORS 2)
endif()
# SIGINT/SIGTERM, full disks, unwritable output folders, stale checkpoints (issue 15).
add_test(NAME robustness_interrupts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_interrupts.sh $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR})
set_tests_properties(robustness_interrupts PROPERTIES LABELS "robustness;regression" TIMEOUT 300 PROCESSORS 2)
if(TARGET pulvis_fem)
  set_tests_properties(robustness_interrupts PROPERTIES ENVIRONMENT PULVIS_MPI=1)
endif()
# Checkpoints: a coupled run killed with SIGKILL and continued from its checkpoint ends bit for bit
# as the uninterrupted run (blade, implicit coupling, clumps; 2 ranks too); bad checkpoints are
# refused (issue 13). The scenes have substrates.
if(TARGET pulvis_fem)
  find_program(PULVIS_MPIRUN_FOR_RESTART NAMES mpirun mpiexec)
  add_test(NAME regression_restart
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_restart.sh $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR}
                   ${PULVIS_MPIRUN_FOR_RESTART})
  set_tests_properties(regression_restart PROPERTIES LABELS "regression" TIMEOUT 900 PROCESSORS 2)
else() # the sanitizer build: the same scenes without their substrates
  add_test(NAME regression_restart
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_restart.sh $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR}
                   --dem-only)
  set_tests_properties(regression_restart PROPERTIES LABELS "regression" TIMEOUT 900)
endif()
# About 630 generated malformed scenes and data files (tests/robustness/README.md): exit 2 with
# file and line for each, never a signal, a hang, exit 1 or an accepted invalid scene.
# Also under the sanitizers (label regression): bad input is where memory errors hide. ASan
# reserves terabytes of address space, so the suite's address-space limit is off there.
if(PULVIS_SANITIZE)
  set(_pulvis_fuzz_limit --mem-limit-gb 0)
endif()
add_test(NAME robustness_fuzz
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/robustness/fuzz.py $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR} --jobs 2 ${_pulvis_fuzz_limit})
set_tests_properties(robustness_fuzz PROPERTIES LABELS "robustness;regression" TIMEOUT 1200 PROCESSORS 2)
# The extreme suite: stiff, soft, fast, hot and forced cases, each with its stated outcome.
add_test(NAME extreme_cases
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_extreme.sh $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR})
set_tests_properties(extreme_cases PROPERTIES LABELS "extreme;regression" TIMEOUT 600)
add_test(NAME regression_plot
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_plot.sh $<TARGET_FILE:pulvis> ${CMAKE_SOURCE_DIR})
set_tests_properties(regression_plot PROPERTIES LABELS regression TIMEOUT 300 SKIP_RETURN_CODE 77)
# A real ParaView draws a short coupled run (GUI from the state file, pvbatch from the script);
# skipped (77) where setup.sh --test has not installed ParaView and Xvfb. The run has a substrate.
if(TARGET pulvis_fem)
  add_test(NAME regression_paraview
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_paraview.sh $<TARGET_FILE:pulvis>
                   ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/paraview-python)
  set_tests_properties(regression_paraview PROPERTIES LABELS "regression;paraview" TIMEOUT 600
                       SKIP_RETURN_CODE 77)
endif()
