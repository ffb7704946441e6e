#include "dockbench/workflow/layout_fit.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>  // IMREAD_* only: decoding is the codecs plugin's
#include <sstream>

#include "dockbench/io/image_io.h"
#include "dockbench/io/report_format.h"

namespace dockbench::workflow {

using calib::LayoutFitStatus;
using calib::LayoutFitStatusName;
using lights::DetectionStatus;
using lights::FramePipeline;
using lights::FramePipelineOptions;
using lights::FrameResult;
using lights::FrameStatus;

namespace {

// The reports' number format, with -0 written as 0.
std::string Fixed(double v, int digits) {
  return io::report_format::Fixed(v == 0.0 ? 0.0 : v, digits);
}

}  // namespace

LayoutFitFrame LayoutFitFrameOf(const FrameResult& result, const Layout& layout,
                                const std::string& name) {
  LayoutFitFrame frame;
  frame.name = name;
  frame.cam_from_station = result.match.best.cam_from_station;
  const std::vector<int>& blob_of_light = result.match.best.blob_of_light;
  for (std::size_t landmark = 0; landmark < blob_of_light.size(); ++landmark) {
    const int blob = blob_of_light[landmark];
    if (blob < 0 || blob >= static_cast<int>(result.detection.blobs.size()) ||
        result.detection.blobs[blob].border_cut ||
        result.detection.blobs[blob].found_at_prediction)
      continue;
    frame.landmark_ids.push_back(layout.landmarks[landmark].id);
    frame.pixels_px.push_back(result.detection.blobs[blob].centroid_px);
    frame.sigmas_px.push_back(result.detection.blobs[blob].centroid_sigma_px);
  }
  return frame;
}

LayoutFitFromImagesResult FitLayoutFromImages(
    const CameraModel& camera, const Layout& start,
    const std::vector<std::string>& image_paths,
    const FramePipelineOptions& pipeline_options, const LayoutFitOptions& options) {
  LayoutFitFromImagesResult out;
  std::string error;
  auto pipeline = FramePipeline::Create(camera, start, pipeline_options, &error);
  if (!pipeline) {
    out.fit.status = LayoutFitStatus::kInvalidInput;
    out.fit.message = error;
    return out;
  }
  std::map<std::string, int> counts;
  std::map<std::string, std::string> first_message;  // status -> its first frame's why
  std::vector<LayoutFitFrame> frames;
  for (const auto& path : image_paths) {
    ++out.frames;
    // A frame that cannot be read (a link loop, a truncated file) or is not
    // the camera's size is counted and passed over, as pose does.
    const cv::Mat image = io::ReadImageFile(path, cv::IMREAD_UNCHANGED, &error);
    FrameResult f;
    if (image.empty()) {
      f.status = FrameStatus::kInvalidImage;
      f.detection.status = DetectionStatus::kInvalidImage;
      f.message = error;
    } else {
      f = pipeline->Process(image);
      if (!f.ok() && !f.message.empty()) f.message = path + ": " + f.message;
    }
    ++counts[FrameStatusName(f.status)];
    first_message.emplace(FrameStatusName(f.status), f.message);
    if (!f.ok()) continue;
    frames.push_back(LayoutFitFrameOf(f, start, path));
  }
  out.statuses.assign(counts.begin(), counts.end());
  out.fit = FitLayout(camera, start, frames, options);
  if (out.fit.status == LayoutFitStatus::kTooFewFrames) {
    // Why frames were not used is the user's next question: the largest
    // class of unused frames, with its first frame's reason.
    std::pair<std::string, int> worst{"", 0};
    for (const auto& [status, n] : counts)
      if (status != "ok" && n > worst.second) worst = {status, n};
    if (worst.second > 0)
      out.fit.message += "; " + std::to_string(worst.second) + " of " +
                         std::to_string(out.frames) + " frames " + worst.first +
                         (first_message[worst.first].empty()
                              ? std::string()
                              : " (first: " + first_message[worst.first] + ")");
  }
  return out;
}

std::string LayoutFitReportMarkdown(const LayoutFitFromImagesResult& r,
                                    const std::string& layout_path) {
  std::ostringstream md;
  const LayoutFitResult& f = r.fit;
  md << "# Layout fitted from footage\n\n";
  md << "Starting layout: `" << layout_path << "`. Images: " << r.frames
     << "; frame statuses:";
  for (const auto& [status, n] : r.statuses) md << " " << status << " " << n << ";";
  md << " status of the fit: " << LayoutFitStatusName(f.status);
  if (!f.message.empty()) md << " (" << f.message << ")";
  md << ".\n\n";
  if (!f.ok()) return md.str();
  md << "Frames used: " << f.frames_used.size() << " (status ok), " << f.observations
     << " light observations. Reprojection RMS with each frame posed on the starting "
        "layout: "
     << Fixed(f.rms_start_px, 3) << " px; after the fit: " << Fixed(f.rms_fitted_px, 3)
     << " px (" << f.iterations << " iterations).\n\n";
  if (!f.frames_rejected.empty()) {
    md << "Frames dropped as unexplained (RMS above "
       << "3x the median frame's and 2 px, then re-solved):";
    for (const auto& [name, rms] : f.frames_rejected)
      md << " " << std::filesystem::path(name).filename().string() << " ("
         << Fixed(rms, 1) << " px);";
    md << "\n\n";
  }
  if (f.intrinsics_free) {
    const auto& c = f.camera;
    const auto& e = f.intrinsic_sigmas;
    md << "Intrinsics freed (fx, fy, cx, cy, k1, k2; 1-sigma): fx " << Fixed(c.fx_px, 2)
       << " +- " << Fixed(e[0], 2) << ", fy " << Fixed(c.fy_px, 2) << " +- "
       << Fixed(e[1], 2) << ", cx " << Fixed(c.cx_px, 2) << " +- " << Fixed(e[2], 2)
       << ", cy " << Fixed(c.cy_px, 2) << " +- " << Fixed(e[3], 2) << ", k1 "
       << Fixed(c.distortion[0], 4) << " +- " << Fixed(e[4], 4) << ", k2 "
       << Fixed(c.distortion[1], 4) << " +- " << Fixed(e[5], 4) << ".\n\n";
  }
  md << "Gauge: centroid and orientation of the starting layout; scale "
     << "as stated when the fit was run (see the layout file's header). Sigmas are "
        "1-sigma in that gauge, "
     << "scaled by the fit's residual variance.\n\n";
  md << "| id | start x, y, z (mm) | fitted x, y, z (mm) | shift (mm) | sigma x, y, z "
        "(mm) | observations | RMS (px) |\n";
  md << "|---|---|---|---|---|---|---|\n";
  auto triple = [](const Eigen::Vector3d& v, int digits) {
    return Fixed(v.x(), digits) + ", " + Fixed(v.y(), digits) + ", " +
           Fixed(v.z(), digits);
  };
  for (const auto& l : f.lights)
    md << "| " << l.id << " | " << triple(l.start_mm, 1) << " | "
       << triple(l.fitted_mm, 1) << " | " << Fixed((l.fitted_mm - l.start_mm).norm(), 1)
       << " | "
       << (l.observations >= 2 ? triple(l.sigma_mm, 1)
                               : std::string("not fitted (seen in < 2 frames)"))
       << " | " << l.observations << " | " << Fixed(l.rms_px, 3) << " |\n";
  return md.str();
}

}  // namespace dockbench::workflow
