# One library for the particle engine; every .cpp in this folder belongs to it.
file(GLOB PULVIS_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/contact/*.cpp)
add_library(pulvis_dem ${PULVIS_DEM_SOURCES})
add_library(pulvis::dem ALIAS pulvis_dem)
target_link_libraries(pulvis_dem PUBLIC pulvis::base PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
# The vectorised pair kernel: sqrt without the errno branch, and selects instead of branches need
# no FP-exception semantics; NaN/Inf behave as before (no -ffast-math). No FMA contraction in the
# AVX-512 clone, so that every clone gives the bits of the scalar code. See pair_kernel.hpp.
set_source_files_properties(pair_kernel.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
