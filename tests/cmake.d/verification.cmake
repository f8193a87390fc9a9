# Verification tests: physics against analytic solutions, conservation laws and published values.
# A listed test whose source is missing fails the configuration (pulvis_add_test), not silently.
foreach(topic energy oblique incline periodic twisting clumps clump_time_step cohesion
              energy_audit freeze)
  pulvis_add_test(NAME verification_${topic}
                  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/verification/test_${topic}.cpp
                  LIBS pulvis::dem LABELS verification TIMEOUT 120)
  target_include_directories(verification_${topic} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/verification)
endforeach()
