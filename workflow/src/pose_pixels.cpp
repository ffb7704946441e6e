#include "dockbench/workflow/pose_pixels.h"

namespace dockbench::workflow {

bool CheckPixelPoseOptions(const PixelPoseOptions& options,
                           std::optional<peer::OpenCvPnpMethod>* opencv_method,
                           std::string* error) {
  std::string why;
  if (!options.estimator.Validate(&why)) {
    *error = "options: " + why;
    return false;
  }
  opencv_method->reset();
  if (options.solver != "dockbench") {
    if (options.solver.rfind("opencv-", 0) == 0)
      *opencv_method = peer::ParseOpenCvPnpMethod(options.solver.substr(7));
    if (!*opencv_method) {
      *error = "--solver: unknown solver '" + options.solver +
               "' (dockbench, opencv-iterative, opencv-epnp, opencv-sqpnp, opencv-ippe)";
      return false;
    }
  }
  if (!options.axis_pair_ids.empty() && options.axis_pair_ids.size() != 2) {
    *error = "--axis-pair: expected two landmark ids ID1,ID2";
    return false;
  }
  return true;
}

std::optional<std::vector<io::PoseRecord>> PosePixelFrames(
    const CameraModel& camera, const Layout& layout,
    const std::vector<io::FrameObservation>& frames, const PixelPoseOptions& options,
    const std::string& source, const std::string& layout_name, std::string* error) {
  std::optional<peer::OpenCvPnpMethod> method;
  if (!CheckPixelPoseOptions(options, &method, error)) return std::nullopt;
  std::vector<io::PoseRecord> records;
  records.reserve(frames.size());
  for (const auto& frame : frames) {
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
      const std::string solver = std::string("opencv-") + peer::OpenCvPnpMethodName(*method) +
                                 (options.opencv_refine_lm ? "+refine-lm" : "");
      records.push_back(
          peer::PoseRecordFromOpenCv(frame.frame_id, frame.landmark_ids, solver,
                               peer::SolveOpenCvPnp(camera, points, frame.pixels_px, *method,
                                              options.opencv_refine_lm)));
      continue;
    }
    PoseEstimatorOptions frame_options = options.estimator;
    if (!options.axis_pair_ids.empty()) {
      int i1 = -1, i2 = -1;
      for (std::size_t i = 0; i < frame.landmark_ids.size(); ++i) {
        if (frame.landmark_ids[i] == options.axis_pair_ids[0]) i1 = static_cast<int>(i);
        if (frame.landmark_ids[i] == options.axis_pair_ids[1]) i2 = static_cast<int>(i);
      }
      if (i1 < 0 || i2 < 0) {
        *error = "--axis-pair: landmark ids not both observed in frame '" +
                 frame.frame_id + "'";
        return std::nullopt;
      }
      frame_options.rpnp.forced_axis_pair = std::make_pair(i1, i2);
    }
    records.push_back(io::PoseRecordFromEstimate(
        frame.frame_id, frame.landmark_ids,
        frame_options.refine ? "dockbench-rpnp+refine" : "dockbench-rpnp",
        EstimatePose(camera, points, frame.pixels_px, frame_options)));
  }
  return records;
}

}  // namespace dockbench::workflow
