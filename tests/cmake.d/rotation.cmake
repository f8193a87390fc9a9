# Verification of the rigid-body rotation integrator (dem/clumps/rigid_rotation.hpp).
pulvis_add_test(NAME verification_rigid_rotation
                SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/verification/test_rigid_rotation.cpp
                LIBS pulvis_dem_clumps LABELS verification TIMEOUT 120)
