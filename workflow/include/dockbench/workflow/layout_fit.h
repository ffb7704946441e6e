// The layout fit on footage (`dockbench layout fit`): every image through
// the lights pipeline, the identified lights of the frames with a pose into
// the bundle adjustment (calib/layout_bundle.h), and its report.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "dockbench/calib/layout_bundle.h"
#include "dockbench/lights/frame.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"

namespace dockbench::workflow {

using calib::LayoutFitFrame;
using calib::LayoutFitOptions;
using calib::LayoutFitResult;

// The whole workflow on footage: every image through the lights pipeline
// (frame.h; give it the cue a symmetric ring needs), the frames with status
// ok and at least min_lights_per_frame lights into FitLayout.
struct LayoutFitFromImagesResult {
  LayoutFitResult fit;
  int frames = 0;                                     // images read
  std::vector<std::pair<std::string, int>> statuses;  // frame status name -> count
};
// What one pipeline result gives the fit: its pose and each matched light's
// centroid and sigma, except lights cut by the image's edge (Blob::border_cut):
// the centroid of the part in view is biased inwards by up to the light's
// radius, which a bundle adjustment would take for the light's position;
// and lights the second look found (Blob::found_at_prediction): found where
// the starting layout predicted them, they are the least independent of it.
LayoutFitFrame LayoutFitFrameOf(const lights::FrameResult& result, const Layout& layout,
                                const std::string& name);
LayoutFitFromImagesResult FitLayoutFromImages(
    const CameraModel& camera, const Layout& start,
    const std::vector<std::string>& image_paths,
    const lights::FramePipelineOptions& pipeline, const LayoutFitOptions& options);

// Markdown report: the fit's figures and, per light, start, fitted, shift,
// 1-sigma and residual.
std::string LayoutFitReportMarkdown(const LayoutFitFromImagesResult& result,
                                    const std::string& layout_path);
}  // namespace dockbench::workflow
