// A camera-frame point's pixel with its derivative in the point: the pose
// refinement's Jacobian and the tracker's measurement model are built from it.
#pragma once

#include <Eigen/Core>

#include "dockbench/pose/camera.h"

namespace dockbench {

// The pixel of point_in_cam (mm) and d pixel / d point_in_cam. False where
// ProjectPoint is false (behind the camera, or no path through the port);
// the outputs are then untouched. Closed form for a camera without a port
// whose distortion is radial-tangential or none, what a camera calibrated in
// water is; autodiff in the three coordinates for the others.
bool ProjectWithJacobian(const CameraModel& camera, const Eigen::Vector3d& point_in_cam,
                         Eigen::Vector2d* pixel, Eigen::Matrix<double, 2, 3>* d_pixel);

}  // namespace dockbench
