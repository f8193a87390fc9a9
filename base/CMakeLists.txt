add_library(pulvis_base scene_node.cpp log.cpp csv_table.cpp output_file.cpp archive.cpp interrupt.cpp)
add_library(pulvis::base ALIAS pulvis_base)
target_include_directories(pulvis_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pulvis_base PUBLIC fmt::fmt yaml-cpp)
# The version has one home, project() in the top CMakeLists.txt; base/version.hpp exposes it.
target_compile_definitions(pulvis_base PUBLIC PULVIS_VERSION="${PROJECT_VERSION}")
# Checkpoints (archive.cpp) in HDF5, Debian's Open MPI flavour (libhdf5-openmpi-dev), the one
# the MPI runs will write in parallel; serial access needs no MPI_Init.
set(HDF5_PREFER_PARALLEL ON)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(MPI REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(WARNING "Pulvis: the HDF5 found (${HDF5_C_INCLUDE_DIRS}) is not the MPI flavour")
endif()
target_include_directories(pulvis_base SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(pulvis_base PRIVATE ${HDF5_C_DEFINITIONS})
target_link_libraries(pulvis_base PRIVATE ${HDF5_C_LIBRARIES})
target_link_libraries(pulvis_base PUBLIC MPI::MPI_C) # archive.hpp: put_parts over a communicator
# The C API from C++ (here and in every library above): without this, Open MPI's mpi.h pulls in
# its deprecated C++ bindings.
target_compile_definitions(pulvis_base PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
