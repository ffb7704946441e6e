# The jobs: what a command runs, between the domain libraries and the
# front-ends (apps/, python/). Poses from labelled pixels (pose_pixels.h)
# and from camera frames (pose_frames.h), with the records and rows they
# print.
add_library(dockbench_workflow
  src/calib_request.cpp
  src/calib_water_request.cpp
  src/layout_fit.cpp
  src/option_table.cpp
  src/pose_filter.cpp
  src/pose_frames.cpp
  src/pixel_run.cpp
  src/pose_pixels.cpp
  src/pose_request.cpp
  src/pose_run.cpp
  src/study_request.cpp
)
add_library(dockbench::workflow ALIAS dockbench_workflow)
target_include_directories(dockbench_workflow PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(dockbench_workflow PROPERTIES EXPORT_NAME workflow)
target_link_libraries(dockbench_workflow
  PUBLIC dockbench::lights dockbench::track dockbench::peer dockbench::calib dockbench::groundtest dockbench::layout dockbench::navigation dockbench::io dockbench::pose
         opencv_core
  PRIVATE opencv_imgproc $<BUILD_INTERFACE:dockbench_warnings>)
dockbench_precompile(dockbench_workflow)
