#include "dockbench/groundtest/robustness.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "dockbench/pose/synthetic.h"

namespace dockbench::groundtest {

std::vector<Rigid3d> ApproachPoses(double from_mm, double to_mm, int n) {
  std::vector<Rigid3d> poses;
  for (int i = 0; i < n; ++i) {
    const double s = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
    const double range = from_mm + s * (to_mm - from_mm);
    // Lateral weave of up to 4 % of the range and a few degrees of attitude.
    const Eigen::Vector3d t(0.04 * range * std::sin(3.0 * s * M_PI),
                            0.02 * range * std::cos(2.0 * s * M_PI), range);
    poses.push_back(MakeCamFromStation(
        {6.0 * std::sin(2.0 * s * M_PI), 4.0 * std::cos(3.0 * s * M_PI),
         3.0 * std::sin(5.0 * s * M_PI)},
        t));
  }
  return poses;
}

FrameScore ScoreFrame(const render::RenderedFrame& truth, const Rigid3d& pose,
                      const lights::FrameResult& r, double max_fraction,
                      double max_rotation_deg) {
  FrameScore s;
  s.has_pose = r.has_pose();
  if (!s.has_pose) return s;
  const Rigid3d& e = r.match.best.cam_from_station;
  s.position_error_mm = (e.translation - pose.translation).norm();
  s.rotation_error_deg = RotationDistanceRad(e.rotation, pose.rotation) * 180.0 / M_PI;
  s.assignment_correct = true;
  const auto& blobs = r.detection.blobs;
  for (std::size_t l = 0; l < truth.lights.size(); ++l) {
    const int b = r.match.best.blob_of_light[l];
    if (b < 0) continue;
    const Eigen::Vector2d& p = blobs[b].centroid_px;
    double d_self = (p - truth.lights[l].pixel).norm();
    bool nearest = truth.lights[l].visible() && d_self <= 3.0;
    for (std::size_t k = 0; k < truth.lights.size() && nearest; ++k)
      if (k != l && truth.lights[k].visible() &&
          (p - truth.lights[k].pixel).norm() < d_self)
        nearest = false;
    s.assignment_correct = s.assignment_correct && nearest;
  }
  s.correct = s.assignment_correct && r.match.status != lights::MatchStatus::kAmbiguous &&
              s.position_error_mm <= max_fraction * pose.translation.norm() &&
              s.rotation_error_deg <= max_rotation_deg;
  return s;
}

std::vector<RobustnessRow> RunRobustnessStudy(const CameraModel& camera,
                                              const Layout& layout,
                                              const RobustnessOptions& o,
                                              std::string* error) {
  std::vector<RobustnessRow> rows;
  if (o.trials < 1 || o.ranges_mm.empty()) {
    if (error) *error = "robustness: need trials >= 1 and at least one range";
    return rows;
  }
  for (double r : o.ranges_mm)
    if (!(r > 0.0 && std::isfinite(r))) {
      if (error) *error = "robustness: ranges must be finite and > 0";
      return rows;
    }
  lights::FramePipelineOptions po = o.pipeline;
  po.track = false;  // every frame on its own: the table measures single frames
  auto pipeline = lights::FramePipeline::Create(camera, layout, po, error);
  if (!pipeline) return rows;
  struct Level {
    const char* name;
    double value;
  };
  std::vector<Level> levels = {{"none", 0.0}};
  for (double v : {1.0, 2.0, 4.0, 6.0, 8.0, 10.0}) levels.push_back({"blur", v});
  for (double v : {0.9, 0.75, 0.6, 0.5}) levels.push_back({"hsv", v});
  for (double v : {0.2, 0.5, 2.0, 3.5}) levels.push_back({"gamma", v});
  for (double v : {0.2, 0.5, 0.8}) levels.push_back({"illumination", v});
  for (std::size_t li = 0; li < levels.size(); ++li) {
    const Level& level = levels[li];
    RobustnessRow row;
    row.deformation = level.name;
    row.level = level.value;
    std::vector<double> errors;
    for (int t = 0; t < o.trials; ++t) {
      std::mt19937_64 rng(DeriveSeed(o.seed, t));  // the same poses at every level
      DockingPoseSampler sampler;
      sampler.range_mm = o.ranges_mm[t % o.ranges_mm.size()];
      sampler.max_yaw_pitch_deg = 25.0;
      sampler.max_roll_deg = 15.0;
      sampler.field_fraction = 0.4;
      const Rigid3d pose = SampleDockingPose(camera, sampler, &rng);
      render::RenderOptions ro = o.render;
      ro.seed = DeriveSeed(o.seed, t, 1);
      const std::string name = level.name;
      if (name == "blur") ro.deformation.blur_sigma_px = level.value;
      if (name == "hsv") ro.deformation.hsv_scale = level.value;
      if (name == "gamma") ro.deformation.gamma = level.value;
      if (name == "illumination") ro.deformation.illumination_strength = level.value;
      const render::RenderedFrame frame =
          render::RenderStation(camera, layout, pose, ro, error);
      if (frame.image.empty()) return {};
      const lights::FrameResult result = pipeline->Process(frame.image);
      const FrameScore score = ScoreFrame(frame, pose, result);
      ++row.frames;
      row.with_pose += score.has_pose;
      row.correct += score.correct;
      if (score.has_pose) errors.push_back(score.position_error_mm);
    }
    if (errors.empty()) {
      row.median_position_error_mm = std::numeric_limits<double>::quiet_NaN();
    } else {
      std::sort(errors.begin(), errors.end());
      row.median_position_error_mm = errors[(errors.size() - 1) / 2];
    }
    rows.push_back(row);
  }
  return rows;
}

namespace {
// The base's deformations, for the header: " (blur 2 px, gamma 0.5)" or "".
std::string BaseDeformationText(const render::RenderOptions& r) {
  std::string parts;
  auto add = [&](const std::string& p) { parts += (parts.empty() ? "" : ", ") + p; };
  if (r.deformation.blur_sigma_px > 0.0)
    add(fmt::format("blur {:g} px", r.deformation.blur_sigma_px));
  if (r.deformation.hsv_scale != 1.0)
    add(fmt::format("hsv {:g}", r.deformation.hsv_scale));
  if (r.deformation.gamma != 1.0) add(fmt::format("gamma {:g}", r.deformation.gamma));
  if (r.deformation.illumination_strength > 0.0)
    add(fmt::format("illumination {:g}", r.deformation.illumination_strength));
  return parts.empty() ? " (no deformation)" : " (" + parts + ")";
}
}  // namespace

std::string RobustnessMarkdown(const std::vector<RobustnessRow>& rows,
                               const RobustnessOptions& o, const std::string& camera_name,
                               const std::string& layout_name) {
  std::string ranges;
  for (double r : o.ranges_mm)
    ranges += (ranges.empty() ? "" : ", ") + fmt::format("{:g}", r / 1000.0);
  std::string md = fmt::format(
      "# Robustness of the image pipeline to image deformations\n\n"
      "Generated by `dockbench robustness` (seed {}): {} rendered frames per level, "
      "ranges {} m in "
      "turn, camera `{}`, layout `{}`, water `{}`. A frame is correct when its status is "
      "not "
      "ambiguous, every matched light has the blob nearest its true projection, the "
      "position error "
      "is under 5 % of the range and the rotation error under 2 deg; the median position "
      "error is "
      "over the frames with a pose. The \"none\" row is the base rendering as given{}; "
      "every other "
      "row sets its own deformation to the row's level in place of the base's and keeps "
      "the base's "
      "others.\n\n"
      "| deformation | level | correct pose | with a pose | median position error (mm) "
      "|\n"
      "|---|---:|---:|---:|---:|\n",
      o.seed, o.trials, ranges, camera_name, layout_name, o.render.water.name,
      BaseDeformationText(o.render));
  for (const auto& r : rows)
    md +=
        fmt::format("| {} | {:g} | {:.0f} % | {:.0f} % | {} |\n", r.deformation, r.level,
                    100.0 * r.correct / r.frames, 100.0 * r.with_pose / r.frames,
                    std::isfinite(r.median_position_error_mm)
                        ? fmt::format("{:.1f}", r.median_position_error_mm)
                        : std::string("n/a"));
  return md;
}

}  // namespace dockbench::groundtest
