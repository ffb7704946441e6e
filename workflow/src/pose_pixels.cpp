#include "dockbench/workflow/pose_pixels.h"

namespace dockbench::workflow {

PixelPoseOptions PixelPoseOptionsOf(const PoseOptions& p) {
  PixelPoseOptions o;
  PoseEstimatorOptions& e = o.estimator;
  e.refine = p.refine;
  e.add_planar_flip_candidates = p.flip;
  e.pixel_sigma_px = p.pixel_sigma_px;
  e.consistency_gate_sigmas = p.consistency_gate;
  e.refine_options.loss = p.loss;
  e.refine_options.loss_scale_px = p.loss_scale_px;
  e.refine_options.attitude_prior = p.attitude_prior;
  // The prior is weighed against the pixels' stated noise when there is one.
  if (p.attitude_prior && p.pixel_sigma_px > 0.0)
    e.refine_options.prior_pixel_sigma_px = p.pixel_sigma_px;
  o.opencv_method = OpenCvMethodOf(p.solver);
  o.opencv_refine_lm = p.opencv_refine_lm;
  o.axis_pair_ids = p.axis_pair_ids;
  return o;
}

bool CheckPixelPoseOptions(const PixelPoseOptions& options, std::string* error) {
  std::string why;
  if (!options.estimator.Validate(&why)) {
    *error = "options: " + why;
    return false;
  }
  if (!options.axis_pair_ids.empty() && options.axis_pair_ids.size() != 2) {
    *error = "--axis-pair: expected two landmark ids ID1,ID2";
    return false;
  }
  return true;
}

std::optional<io::PoseRecord> PosePixelFrame(
    const CameraModel& camera, const Layout& layout, const io::FrameObservation& frame,
    const PixelPoseOptions& options, const std::string& source,
    const std::string& layout_name, std::string* error) {
  const std::optional<peer::OpenCvPnpMethod> method = options.opencv_method;
  std::vector<Eigen::Vector3d> points;
  for (int id : frame.landmark_ids) {
    const int index = layout.IndexOf(id);
    if (index < 0) {
      *error = source + ": frame '" + frame.frame_id + "': landmark id " +
               std::to_string(id) + " is not in layout " + layout_name;
      return std::nullopt;
    }
    points.push_back(layout.landmarks[index].position_in_station_mm);
  }
  if (method) {
    const std::string solver = std::string("opencv-") +
                               peer::OpenCvPnpMethodName(*method) +
                               (options.opencv_refine_lm ? "+refine-lm" : "");
    return peer::PoseRecordFromOpenCv(
        frame.frame_id, frame.landmark_ids, solver,
        peer::SolveOpenCvPnp(camera, points, frame.pixels_px, *method,
                             options.opencv_refine_lm));
  }
  PoseEstimatorOptions frame_options = options.estimator;
  if (!options.axis_pair_ids.empty()) {
    int i1 = -1, i2 = -1;
    for (std::size_t i = 0; i < frame.landmark_ids.size(); ++i) {
      if (frame.landmark_ids[i] == options.axis_pair_ids[0]) i1 = static_cast<int>(i);
      if (frame.landmark_ids[i] == options.axis_pair_ids[1]) i2 = static_cast<int>(i);
    }
    if (i1 < 0 || i2 < 0) {
      *error =
          "--axis-pair: landmark ids not both observed in frame '" + frame.frame_id + "'";
      return std::nullopt;
    }
    frame_options.rpnp.forced_axis_pair = std::make_pair(i1, i2);
  }
  return io::PoseRecordFromEstimate(
      frame.frame_id, frame.landmark_ids,
      frame_options.refine ? "dockbench-rpnp+refine" : "dockbench-rpnp",
      EstimatePose(camera, points, frame.pixels_px, frame_options));
}

std::optional<std::vector<io::PoseRecord>> PosePixelFrames(
    const CameraModel& camera, const Layout& layout,
    const std::vector<io::FrameObservation>& frames, const PixelPoseOptions& options,
    const std::string& source, const std::string& layout_name, std::string* error) {
  if (!CheckPixelPoseOptions(options, error)) return std::nullopt;
  std::vector<io::PoseRecord> records;
  records.reserve(frames.size());
  for (const auto& frame : frames) {
    auto record =
        PosePixelFrame(camera, layout, frame, options, source, layout_name, error);
    if (!record) return std::nullopt;
    records.push_back(std::move(*record));
  }
  return records;
}

}  // namespace dockbench::workflow
