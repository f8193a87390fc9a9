# The multisphere generator (dem/shapes/): distance transform, voxelisation, Euclidean clumps.
pulvis_add_test(NAME unit_clump_generator SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_clump_generator.cpp
                LIBS pulvis_dem_shapes LABELS unit)
