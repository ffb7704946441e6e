// The second look: once a frame has a pose, a light of the layout that the
// pose puts inside the image but the detection did not give is looked for
// again where it should be.
//
// Why: the colour key finds a light by its coloured halo, and a halo that
// lies on bright structure (the funnel's rim of the pool footage) and is
// combed by interlacing and motion breaks into slivers that no test of a
// whole frame can tell from the rim's own blue-lit slivers (docs/lights.md,
// frame 6415). Near a predicted light the question is narrower: is there a
// light's white core there, with its halo beside it? A core is a patch where
// every channel is near full scale, outside the key, lying wholly inside the
// search window (the rim, which runs out of it, is not a core), with keyed
// halo pixels around it strongly coloured somewhere (the key's
// min_peak_excess). It is measured as the detector measures a keyed light
// (its centroid weighed in the weakest channel, which rises only in the
// core), with the keyed pixels near it as its halo.
//
// What it finds only enters a pose through the matcher's gate (FramePipeline
// runs the look; LightMatcher::Extend gates it), so the window may be wide:
// a few times the predicted light's pixel uncertainty.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "dockbench/lights/detect.h"

namespace dockbench::lights {

// The core nearest predicted_px (image pixels) within radius_px, measured as
// a blob (found_at_prediction set), or nullopt: no such core, the detection
// was not colour keyed or failed, or the prediction is not finite. image and
// options as given to DetectLights, which returned detection.
std::optional<Blob> FindKeyedLightNear(const cv::Mat& image,
                                       const DetectorOptions& options,
                                       const LightDetection& detection,
                                       const Eigen::Vector2d& predicted_px,
                                       double radius_px);

}  // namespace dockbench::lights
