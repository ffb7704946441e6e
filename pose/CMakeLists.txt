# The core: geometry, the camera model with its ports, layouts and their
# symmetries, RPnP, the refinement, covariance and the pose pipeline. No
# files, no OpenCV beyond core types: reading and writing is dockbench::io,
# OpenCV's solvers dockbench::peer.
add_library(dockbench_pose
  src/camera.cpp
  src/covariance.cpp
  src/estimate.cpp
  src/euler.cpp
  src/flat_port.cpp
  src/dome_port.cpp
  src/layout.cpp
  src/projection_jacobian.cpp
  src/refine.cpp
  src/rigid3.cpp
  src/real_roots.cpp
  src/rpnp.cpp
  src/outcome.cpp
  src/status.cpp
  src/symmetry.cpp
  src/synthetic.cpp
)
add_library(dockbench::pose ALIAS dockbench_pose)
target_include_directories(dockbench_pose PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(dockbench_pose PROPERTIES EXPORT_NAME pose)
target_link_libraries(dockbench_pose
  PUBLIC Eigen3::Eigen opencv_core
  PRIVATE Ceres::ceres $<BUILD_INTERFACE:dockbench_warnings>)
dockbench_precompile(dockbench_pose <ceres/ceres.h>)
