# `import dockbench`: the libraries' functions on numpy arrays (docs/python.md).
# The build tree's python/ folder is importable (PYTHONPATH); `cmake
# --install` puts the module into the prefix's site-packages.
# NO_EXTRAS: no link-time optimisation of the module against libraries built
# without it; visibility is set below.
pybind11_add_module(dockbench_python NO_EXTRAS dockbench_module.cpp camera_binding.cpp
  layout_binding.cpp pose_binding.cpp lights_binding.cpp track_binding.cpp calib_binding.cpp
  study_binding.cpp design_binding.cpp)
set_target_properties(dockbench_python PROPERTIES OUTPUT_NAME dockbench
  CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(dockbench_python PRIVATE dockbench::pose dockbench::io dockbench::peer
  dockbench::groundtest dockbench::layout dockbench::lights dockbench::track dockbench::workflow dockbench::calib
  dockbench_warnings)
# Glue between Python and the libraries, which keep their own optimisation.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(dockbench_python PRIVATE -O1)
endif()
install(TARGETS dockbench_python LIBRARY DESTINATION ${DOCKBENCH_PYTHON_INSTALL_DIR})
# The type stubs beside the module, in the build tree and installed.
configure_file(dockbench.pyi ${CMAKE_CURRENT_BINARY_DIR}/dockbench.pyi COPYONLY)
install(FILES dockbench.pyi DESTINATION ${DOCKBENCH_PYTHON_INSTALL_DIR})
