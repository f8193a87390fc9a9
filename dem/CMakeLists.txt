# One library for the particle engine; every .cpp in this folder belongs to it.
file(GLOB PULVIS_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pulvis_dem ${PULVIS_DEM_SOURCES})
add_library(pulvis::dem ALIAS pulvis_dem)
target_link_libraries(pulvis_dem PUBLIC pulvis::base PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
