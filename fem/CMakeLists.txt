# The deal.II substrate model (pulvis::fem): heat conduction in the build plate and the fused
# part. Never depends on dem/ or coupling/. Few translation units: deal.II headers compile slowly,
# and all templates are instantiated once, in heat_solver.cc (the checkpoint members in
# heat_solver_checkpoint.cc, the part's growth in heat_solver_growth.cc).
add_library(pulvis_fem settings.cpp scene_reader.cpp gmsh_check.cpp heat_solver.cc
            heat_solver_checkpoint.cc heat_solver_growth.cc substrate.cc)
add_library(pulvis::fem ALIAS pulvis_fem)
target_link_libraries(pulvis_fem PUBLIC pulvis::base)

# deal.II's own configuration (DEAL_II_CXX_FLAGS) forces -std=c++17 and its warning set; the
# project's flags are kept instead: only deal.II's include directories (as system headers, so
# that -Wshadow/-Wpedantic stay quiet), definitions and the release library are taken over.
set(_pulvis_dealii_includes ${DEAL_II_INCLUDE_DIRS})
list(REMOVE_ITEM _pulvis_dealii_includes /usr/include)
target_include_directories(pulvis_fem SYSTEM PUBLIC ${_pulvis_dealii_includes})
target_compile_definitions(pulvis_fem PUBLIC ${DEAL_II_USER_DEFINITIONS})
# DEAL_II_LIBRARIES_RELEASE: libdeal.ii.so and everything it links (PETSc, p4est, MPI, TBB, ...).
target_link_libraries(pulvis_fem PUBLIC ${DEAL_II_LIBRARIES_RELEASE})
