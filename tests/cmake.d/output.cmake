pulvis_add_test(NAME unit_vtk_output SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_vtk_output.cpp
                LIBS pulvis::dem VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOXMLParser
                LABELS unit)
pulvis_add_test(NAME unit_paraview_view
                SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_paraview_view.cpp
                LIBS pulvis::dem VTK::CommonCore VTK::IOXMLParser LABELS unit)
