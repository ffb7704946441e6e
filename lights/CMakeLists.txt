# From camera frames to poses: light extraction, correspondence of blobs to
# the layout's lights, the per-frame pipeline and the
# sequence report. What runs on a vehicle.
add_library(dockbench_lights
  src/background_map.cpp
  src/blob_photometry.cpp
  src/components.cpp
  src/core_centre.cpp
  src/cut_disc.cpp
  src/conic.cpp
  src/detect.cpp
  src/frame.cpp
  src/assignment_search.cpp
  src/attitude_check.cpp
  src/match.cpp
  src/match_stages.cpp
  src/outcome.cpp
  src/second_look.cpp
  src/sequence_log.cpp
  src/sequence_report.cpp
  src/threshold.cpp
  src/unseen_lights.cpp
  src/windowed_centroid.cpp
  src/ambiguity_spread.cpp
)
add_library(dockbench::lights ALIAS dockbench_lights)
target_include_directories(dockbench_lights PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(dockbench_lights PROPERTIES EXPORT_NAME lights)
target_link_libraries(dockbench_lights
  PUBLIC dockbench::pose dockbench::io opencv_core
  PRIVATE opencv_imgproc
          $<BUILD_INTERFACE:dockbench_warnings>)
dockbench_precompile(dockbench_lights)
