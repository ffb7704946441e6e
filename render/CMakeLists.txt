# Synthetic images for tests, studies and demos: a docking station's lights
# (render.h) and calibration targets seen through any camera (target.h).
# Not needed on a vehicle: the
# pipeline (lights/) and the calibration (calib/) do not link it.
add_library(dockbench_render
  src/deform.cpp
  src/blurred_disc.cpp
  src/render.cpp
  src/target.cpp
  src/trajectory.cpp
  src/water.cpp
)
add_library(dockbench::render ALIAS dockbench_render)
target_include_directories(dockbench_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(dockbench_render PROPERTIES EXPORT_NAME render)
target_link_libraries(dockbench_render
  PUBLIC dockbench::pose dockbench::io dockbench::calib opencv_core
  PRIVATE opencv_aruco opencv_imgproc fmt::fmt $<BUILD_INTERFACE:dockbench_warnings>)
dockbench_precompile(dockbench_render)
