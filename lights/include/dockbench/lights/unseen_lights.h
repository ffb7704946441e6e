// The lights a pose says should be in the image and are not. A station's
// lights are emitters, brighter than anything around them in their colour:
// where an assignment's pose puts one in clear view, the detection (and the
// second look) finds it. Geometry alone, inside a gate widened by the
// layout's error, also fits a station to other bright patterns with the
// right spacing (a checkerboard's white squares under water: the pool's
// calibration views gave `ok` from six squares); the lights that such a
// pose puts where there is nothing tell it apart (docs/lights.md, "No
// station where there is none").
#pragma once

#include <vector>

#include "dockbench/lights/detect.h"
#include "dockbench/lights/match.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"

namespace dockbench::lights {

struct UnseenLights {
  int seen = 0;             // lights the assignment matched
  std::vector<int> unseen;  // layout ids in clear view without a blob
  double margin_px = 0.0;   // how far inside the image "clear view" began
};

// The assignment's lights in clear view without a blob: in front of the
// camera, the camera on their lit side (within their emission half-angle
// when the layout gives one), and inside the image by the radius the
// matched lights appear with (at least 16 px): a light whose halo the edge
// cuts may be rejected as a cap, and is not counted.
UnseenLights CountUnseenLights(const CameraModel& camera, const Layout& layout,
                               const std::vector<Blob>& blobs,
                               const LightAssignment& assignment);

// With more unseen lights than max_unseen_per_seen times the seen ones, the
// match becomes kUnseenLights (no pose) with a message naming them.
void RefuseUnseenLights(const CameraModel& camera, const Layout& layout,
                        const std::vector<Blob>& blobs, double max_unseen_per_seen,
                        MatchResult* match);

}  // namespace dockbench::lights
