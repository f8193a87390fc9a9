# Verification tests of the thermal model (docs/verification.md, "Particle heat"): conduction, convection, radiation,
# conservation, E*(T), sub-stepping, and its absence in a scene without heat.
# A listed test whose source is missing fails the configuration (pulvis_add_test), not silently.
foreach(topic conduction exchange bed softening stability absent replay)
  pulvis_add_test(NAME verification_heat_${topic}
                  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/verification/test_heat_${topic}.cpp
                  LIBS pulvis::dem LABELS verification TIMEOUT 120)
  target_include_directories(verification_heat_${topic} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/verification)
endforeach()
