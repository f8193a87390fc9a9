# Multisphere templates (dem/clumps/): mass properties of the union, exposed areas, template files.
pulvis_add_test(NAME unit_clump_template SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_clump_template.cpp
                LIBS pulvis_dem_clumps LABELS unit)
