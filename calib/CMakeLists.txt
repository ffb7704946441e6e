add_library(dockbench_calib
  src/calibration_status.cpp
  src/calibrate.cpp
  src/compare.cpp
  src/detect.cpp
  src/layout_bundle.cpp
  src/detection_cache.cpp
  src/port_prediction.cpp
  src/refractive.cpp
  src/report.cpp
  src/uncertainty.cpp
  src/water_report.cpp
  src/target.cpp
  src/view_set.cpp
  src/water_calibration.cpp
)
add_library(dockbench::calib ALIAS dockbench_calib)
target_include_directories(dockbench_calib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(dockbench_calib PROPERTIES EXPORT_NAME calib)
target_link_libraries(dockbench_calib
  PUBLIC dockbench::pose dockbench::io opencv_core
  PRIVATE opencv_aruco opencv_calib3d opencv_features2d opencv_imgproc
    Ceres::ceres nlohmann_json::nlohmann_json $<BUILD_INTERFACE:dockbench_warnings>)
dockbench_precompile(dockbench_calib <ceres/ceres.h>)
