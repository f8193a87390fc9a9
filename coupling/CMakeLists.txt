# The DEM-FEM exchange: the macro step (macro_step.hpp), the plate exchange and its schemes
# (plate_exchange.hpp), the coupling options (coupling_options.hpp) and the stability estimate of
# the explicit scheme (stability.hpp). It is the only library that sees both models; without
# deal.II it holds the parts that need no substrate (the macro step, the acceleration), and the application
# (app/) runs every scene without a substrate.
add_library(pulvis_coupling macro_step.cpp acceleration.cpp)
add_library(pulvis::coupling ALIAS pulvis_coupling)
target_link_libraries(pulvis_coupling PUBLIC pulvis::dem)
if(TARGET pulvis_fem)
  target_sources(pulvis_coupling PRIVATE plate_exchange.cpp plate_exchange_checkpoint.cpp stability.cpp)
  target_link_libraries(pulvis_coupling PUBLIC pulvis::fem)
  target_compile_definitions(pulvis_coupling PUBLIC PULVIS_HAVE_DEALII)
endif()
