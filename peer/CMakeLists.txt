# The peer: OpenCV's solvePnP family on dockbench's inputs, for side-by-side
# comparison (pose --solver opencv-*, the ground study's OpenCV solvers, the
# benchmarks). It alone links OpenCV's calib3d for poses; a program that
# only estimates poses (dockbench::pose) does not.
add_library(dockbench_peer
  src/opencv_pnp.cpp
)
add_library(dockbench::peer ALIAS dockbench_peer)
target_include_directories(dockbench_peer PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(dockbench_peer PROPERTIES EXPORT_NAME peer)
target_link_libraries(dockbench_peer
  PUBLIC dockbench::pose dockbench::io
  PRIVATE opencv_calib3d $<BUILD_INTERFACE:dockbench_warnings>)
