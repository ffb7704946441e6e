#include "dockbench/workflow/pose_frames.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace dockbench::workflow {

// The per-frame pipeline's vocabulary, which this loop prints.
using lights::Blob;
using lights::DetectionStatus;
using lights::FramePipeline;
using lights::FramePipelineOptions;
using lights::FrameResult;
using lights::FrameStatus;

using nlohmann::json;

std::optional<FramePipelineOptions> PipelineOptionsOf(const CameraModel& camera,
                                                      const Layout& layout,
                                                      const PoseOptions& options,
                                                      std::string* error) {
  FramePipelineOptions o;
  o.detector.channel.mode = options.channel;
  o.detector.threshold.window_px = options.threshold_window_px;
  o.detector.threshold.percent = options.threshold_percent;
  // The key by default, unless the user set up the threshold: an option of
  // the threshold's asks for it (and would not act under the key).
  lights::ColourKeyChoice key = options.colour_key;
  if (key == lights::ColourKeyChoice::kAuto)
    for (const char* threshold_option :
         {"--channel", "--merge", "--threshold-window", "--threshold-percent"})
      if (options.given.count(threshold_option)) key = lights::ColourKeyChoice::kOff;
  if (std::string why; !ChooseColourKey(key, layout, &o.detector.colour_key, &why)) {
    *error = "--colour-key: " + why;
    return std::nullopt;
  }
  o.detector.merge = options.merge;
  if (!options.roi.empty()) {
    const auto& r = options.roi;
    if (r.size() != 4) {
      *error = "--roi: expected X,Y,WIDTH,HEIGHT";
      return std::nullopt;
    }
    o.detector.roi = cv::Rect(r[0], r[1], r[2], r[3]);
    if (r[2] <= 0 || r[3] <= 0 ||
        (o.detector.roi & cv::Rect(0, 0, camera.width_px, camera.height_px)) !=
            o.detector.roi) {
      *error = "--roi: " + std::to_string(r[2]) + "x" + std::to_string(r[3]) + "+" +
               std::to_string(r[0]) + "+" + std::to_string(r[1]) + " is not inside the " +
               std::to_string(camera.width_px) + "x" + std::to_string(camera.height_px) +
               " image";
      return std::nullopt;
    }
  }
  o.match.centroid_sigma_px = options.centroid_sigma_px;
  if (options.given.count("--centroid-sigma-floor")) {
    o.detector.centroid_sigma_floor_px = options.centroid_sigma_floor_px;
    // The matcher floors the sigmas its covariance takes as the detector
    // does (0.02 px): the given floor is theirs too (the matcher's must be
    // above 0; its gate keeps its own floor, gate_sigma_floor_px).
    o.match.sigma_floor_px = std::max(options.centroid_sigma_floor_px, 1e-6);
  }
  o.detector.shot_noise = options.shot_noise;
  o.match.layout_sigma_mm = options.layout_sigma_mm;
  o.match.attitude_prior = options.attitude_prior;
  o.track = options.track;
  o.second_look = options.second_look;
  o.max_unseen_per_seen = options.max_unseen_per_seen;
  o.max_ambiguous_offset = options.max_ambiguous_spread.at(0);
  o.max_ambiguous_axis_deg = options.max_ambiguous_spread.at(1);
  return o;
}

std::optional<FramePoser> FramePoser::Create(const CameraModel& camera,
                                             const Layout& layout,
                                             const PoseOptions& options,
                                             std::string* error, int frame_stride,
                                             double source_fps, bool frames_have_times) {
  const std::optional<FramePipelineOptions> o =
      PipelineOptionsOf(camera, layout, options, error);
  if (!o) return std::nullopt;
  std::optional<navigation::StationSurvey> survey;
  if (!options.survey_path.empty()) {
    survey = navigation::ReadStationSurveyFile(options.survey_path, error);
    if (!survey) return std::nullopt;
  }
  const int parity = options.field == VideoField::kEven  ? 0
                     : options.field == VideoField::kOdd ? 1
                                                         : -1;
  const std::string field = VideoFieldName(options.field);
  // Interlaced video: one field, with the camera of that field.
  CameraModel pipeline_camera =
      parity >= 0 ? lights::FieldCamera(camera, parity) : camera;
  if (parity >= 0 && pipeline_camera.height_px < 1) {
    *error = "--field " + field + ": the camera's images have " +
             std::to_string(camera.height_px) + " row(s): no " + field + " field";
    return std::nullopt;
  }
  auto pipeline = FramePipeline::Create(pipeline_camera, layout, *o, error);
  if (!pipeline) {
    if (parity >= 0)
      *error = "--field " + field + " (a " + std::to_string(camera.width_px) + " x " +
               std::to_string(pipeline_camera.height_px) + " field of the " +
               std::to_string(camera.width_px) + " x " +
               std::to_string(camera.height_px) + " camera): " + *error;
    return std::nullopt;
  }
  std::optional<PoseFilter> filter;
  if (options.filter) {
    // The blobs are the pipeline's pixels: a field's with --field.
    filter = PoseFilter::Create(pipeline_camera, layout, options, frame_stride, error,
                                source_fps, frames_have_times);
    if (!filter) return std::nullopt;
    if (options.second_look) filter->LookWith(o->detector);
  }
  return FramePoser(camera, std::move(pipeline_camera), layout, options,
                    std::move(survey), std::move(*pipeline), parity, std::move(filter));
}

FramePose FramePoser::Process(const std::string& frame, const cv::Mat& image,
                              const std::string& read_error, cv::Mat* pipeline_image,
                              std::optional<double> time_s) {
  FramePose pose;
  pose.frame = frame;
  cv::Mat seen = image;
  if (read_error.empty() && !image.empty() &&
      (image.cols != camera_.width_px || image.rows != camera_.height_px)) {
    // Said here, with the frame's name and the user's camera (not the field's).
    pose.lights.status = FrameStatus::kInvalidImage;
    pose.lights.message = frame + ": the image is " + std::to_string(image.cols) + " x " +
                          std::to_string(image.rows) + " px, the camera file's " +
                          std::to_string(camera_.width_px) + " x " +
                          std::to_string(camera_.height_px) + " px";
    pose.lights.detection.status = DetectionStatus::kInvalidImage;
    pose.lights.detection.message = pose.lights.message;
  } else if (read_error.empty()) {
    if (field_parity_ >= 0 && !seen.empty() && seen.rows == camera_.height_px)
      seen = lights::ExtractField(seen, field_parity_);
    pose.lights = pipeline_.Process(seen);
  } else {
    pose.lights.status = FrameStatus::kInvalidImage;
    pose.lights.message = read_error;
    pose.lights.detection.status = DetectionStatus::kInvalidImage;
    pose.lights.detection.message = read_error;
  }
  if (pipeline_image) *pipeline_image = seen;
  if (filter_) pose.filter = filter_->Step(pose.lights, time_s, frame, seen);
  if (!pose.has_pose()) return pose;
  for (std::size_t l = 0; l < layout_.landmarks.size(); ++l)
    if (pose.lights.match.best.blob_of_light[l] >= 0)
      pose.matched_ids.push_back(layout_.landmarks[l].id);
  if (survey_ && !pose.lights.match.estimate.candidates.empty())
    pose.navigation = navigation::CameraNavigationFix(
        *survey_,
        pose.lights.match.estimate.candidates[0].cam_from_station.Inverse().translation);
  return pose;
}

FramesResult PoseFrames(FramePoser& poser, const io::FrameReader& next,
                        const FramePoseSink& on_frame, bool keep_sequence,
                        const FrameTimeOf& time_of) {
  FramesResult result;
  std::string name, read_error;
  cv::Mat image, seen;
  while (next(&name, &image, &read_error)) {
    ++result.frames;
    const FramePose pose = poser.Process(name, image, read_error, &seen,
                                         time_of ? time_of(name) : std::nullopt);
    if (keep_sequence) result.sequence.push_back(SequenceFrameOf(pose));
    if (std::string why; !on_frame(pose, seen, &why)) {
      result.status = FramesStatus::kStopped;
      result.message = why;
      return result;
    }
  }
  if (result.frames == 0) {
    result.status = FramesStatus::kNoFrames;
    result.message = "no frame could be read";
  }
  return result;
}

lights::SequenceFrame SequenceFrameOf(const FramePose& pose) {
  lights::SequenceFrame s = lights::SequenceFrameFrom(pose.frame, pose.lights);
  if (const auto& f = pose.filter) {
    s.filter = true;
    if (f->has_state) s.filtered_cam_from_station = f->state.CamFromStation();
    s.nis = f->nis;
    s.nis_dof = f->nis_dof;
  }
  return s;
}

io::PoseRecord PoseRecordFromFrame(const FramePose& pose) {
  const FrameResult& lf = pose.lights;
  io::PoseRecord r;
  r.frame = pose.frame;
  r.solver = "dockbench-lights";
  r.message = lf.message;
  r.status = FrameStatusName(lf.status);
  r.outcome = OutcomeOf(lf.status);
  r.ok = lf.has_pose();
  if (r.ok) {
    r.ids = pose.matched_ids;
    r.candidates = lf.match.estimate.candidates;
    r.covariance = lf.match.estimate.covariance;
    r.second_to_best_cost_ratio = lf.match.estimate.second_to_best_cost_ratio;
  }
  return r;
}

json FramePoseJson(const FramePose& pose, const Layout& layout, bool all_candidates,
                   bool track) {
  const FrameResult& lf = pose.lights;
  json j = io::PoseRecordJson(PoseRecordFromFrame(pose), all_candidates);
  j["detection"] = {{"status", DetectionStatusName(lf.detection.status)},
                    {"blobs", lf.detection.blobs.size()},
                    {"components", lf.detection.components},
                    {"rejected", lf.detection.rejected.size()},
                    {"colour_keyed", lf.detection.colour_keyed}};
  j["time_ms"] = {{"detect", lf.detect_ms}, {"match", lf.match_ms}};
  // What was measured, so a user can check an identity against the image.
  auto blob_json = [&](int index, json entry) {
    if (index < 0 || index >= static_cast<int>(lf.detection.blobs.size())) return entry;
    const Blob& b = lf.detection.blobs[index];
    entry["pixel"] = {b.centroid_px.x(), b.centroid_px.y()};
    entry["sigma_px"] = b.centroid_sigma_px;
    entry["area_px"] = b.area_px;
    if (b.border_cut) entry["border_cut"] = true;
    if (b.found_at_prediction) entry["found_at_prediction"] = true;
    return entry;
  };
  json unmatched = json::array();
  for (const auto& u : lf.match.unmatched)
    unmatched.push_back(blob_json(u.blob, {{"blob", u.blob}, {"reason", u.reason}}));
  j["unmatched_blobs"] = unmatched;
  if (pose.has_pose()) {
    j["matched_ids"] = pose.matched_ids;
    json lights = json::array();
    for (std::size_t l = 0; l < layout.landmarks.size(); ++l)
      if (const int blob = lf.match.best.blob_of_light[l]; blob >= 0)
        lights.push_back(
            blob_json(blob, {{"id", layout.landmarks[l].id}, {"blob", blob}}));
    j["lights"] = lights;
    j["assignment"] = {{"method", lf.match.method},
                       {"hypotheses", lf.match.hypotheses},
                       {"chi2", lf.match.best.chi2},
                       {"dof", lf.match.best.dof},
                       {"cue_cost", lf.match.best.cue_cost},
                       {"centroid_sigma_px", lf.match.pixel_sigma_px}};
    if (!lf.match.alternatives.empty()) {
      json alternatives = json::array();
      for (const auto& alt : lf.match.alternatives) {
        json p = io::PoseJson(alt.cam_from_station);
        p["score_minus_best"] = alt.score - lf.match.best.score;
        alternatives.push_back(p);
      }
      j["assignment"]["alternatives"] = alternatives;
    }
  }
  if (track) j["tracking"] = TrackingStateName(lf.tracking);
  if (pose.filter) j["filter"] = FilterJson(*pose.filter);
  if (const auto& fix = pose.navigation)
    j["navigation"] = {{"latitude_deg", fix->latitude_deg},
                       {"longitude_deg", fix->longitude_deg},
                       {"depth_m", fix->depth_m},
                       {"ned_from_station_m",
                        {fix->ned_from_station_m.x(), fix->ned_from_station_m.y(),
                         fix->ned_from_station_m.z()}}};
  return j;
}

std::string FramePoseCsvHeader(bool filter) {
  return io::PoseCsvColumns() +
         ",num_blobs,matched_ids,unmatched_blobs,tracking,latitude_deg,longitude_deg,"
         "depth_m,north_m,east_m,down_m" +
         (filter ? FilterCsvHeader() : std::string()) + "\n";
}

std::string FramePoseCsvRow(const FramePose& pose) {
  const FrameResult& lf = pose.lights;
  std::ostringstream ss;
  ss.precision(12);
  ss << io::PoseCsvRow(PoseRecordFromFrame(pose)) << "," << lf.detection.blobs.size()
     << ",";
  for (std::size_t i = 0; i < pose.matched_ids.size(); ++i)
    ss << (i ? ";" : "") << pose.matched_ids[i];
  ss << "," << lf.match.unmatched.size() << "," << TrackingStateName(lf.tracking);
  if (const auto& fix = pose.navigation)
    ss << "," << fix->latitude_deg << "," << fix->longitude_deg << "," << fix->depth_m
       << "," << fix->ned_from_station_m.x() << "," << fix->ned_from_station_m.y() << ","
       << fix->ned_from_station_m.z();
  else
    ss << ",,,,,,";
  if (pose.filter) ss << FilterCsvColumns(*pose.filter);
  return ss.str();
}

namespace {

// Text readable on a bright halo or a dark background: a dark outline under it.
void OutlinedText(cv::Mat* view, const std::string& text, cv::Point at, double scale,
                  const cv::Scalar& colour, int thickness = 1) {
  cv::putText(*view, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0),
              thickness + 3, cv::LINE_AA);
  cv::putText(*view, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness,
              cv::LINE_AA);
}

// The rejected blobs' reasons, most frequent first: "12 too small, 3 weakly
// coloured".
std::string RejectionCounts(const lights::LightDetection& d) {
  std::map<std::string, int> counts;
  for (const auto& r : d.rejected) ++counts[r.reason];
  std::vector<std::pair<int, std::string>> order;
  for (const auto& [reason, n] : counts) order.push_back({-n, reason});
  std::sort(order.begin(), order.end());
  std::string text;
  for (std::size_t i = 0; i < order.size() && i < 3; ++i)
    text += (i ? ", " : "") + std::to_string(-order[i].first) + " " + order[i].second;
  if (order.size() > 3) text += ", ...";
  return text;
}

// What each mark means, in the bottom-left corner.
void DrawLegend(cv::Mat* view, const lights::FrameResult& f) {
  struct Entry {
    cv::Scalar colour;
    int marker;  // -1: a circle
    std::string text;
  };
  std::vector<Entry> entries = {
      {cv::Scalar(0, 255, 255), -1, "blob (the detection's)"},
      {cv::Scalar(0, 140, 255), -1, "blob found by the second look"},
      {cv::Scalar(0, 0, 255), cv::MARKER_TILTED_CROSS, "blob no light explains"},
      {cv::Scalar(0, 255, 0), cv::MARKER_CROSS,
       "layout at the pose; axes x red, y green, z blue"}};
  if (!f.detection.rejected.empty())
    entries.push_back(
        {cv::Scalar(160, 160, 160), -1, "rejected: " + RejectionCounts(f.detection)});
  const int line = 18;
  int y = view->rows - 10 - line * static_cast<int>(entries.size() - 1);
  for (const Entry& e : entries) {
    const cv::Point mark(16, y - 5);
    if (e.marker < 0)
      cv::circle(*view, mark, 6, e.colour, 2, cv::LINE_AA);
    else
      cv::drawMarker(*view, mark, e.colour, e.marker, 12, 2);
    OutlinedText(view, e.text, cv::Point(30, y), 0.45, cv::Scalar(255, 255, 255));
    y += line;
  }
}

// The frame's status and, with a pose, how well it fits, in the top-left.
void DrawStatus(cv::Mat* view, const lights::FrameResult& f) {
  std::ostringstream line;
  line << FrameStatusName(f.status);
  if (f.has_pose()) {
    line.precision(2);
    line << std::fixed << ": " << f.match.best.matched << " lights, RMS "
         << f.match.best.rms_px << " px, chi2 " << f.match.best.chi2 << " / "
         << f.match.best.dof;
  }
  // Green: one assignment explains the frame; orange: a pose among others
  // (ambiguous); red: no pose.
  const cv::Scalar colour = f.ok()         ? cv::Scalar(0, 255, 0)
                            : f.has_pose() ? cv::Scalar(0, 165, 255)
                                           : cv::Scalar(0, 0, 255);
  OutlinedText(view, line.str(), cv::Point(10, 24), 0.65, colour, 2);
  if (!f.has_pose() && !f.message.empty())
    OutlinedText(view, f.message.substr(0, 110), cv::Point(10, 46), 0.45,
                 cv::Scalar(255, 255, 255));
}

}  // namespace

cv::Mat AnnotateFrame(const cv::Mat& image, const CameraModel& camera,
                      const Layout& layout, const FrameResult& f) {
  cv::Mat view;
  if (image.depth() == CV_16U)
    image.convertTo(view, CV_8U, 1.0 / 257.0);
  else
    view = image.clone();
  if (view.channels() == 1) cv::cvtColor(view, view, cv::COLOR_GRAY2BGR);
  if (view.channels() == 4) cv::cvtColor(view, view, cv::COLOR_BGRA2BGR);
  auto pt = [](const Eigen::Vector2d& p) {
    return cv::Point(cvRound(p.x()), cvRound(p.y()));
  };
  for (const auto& r : f.detection.rejected)
    cv::circle(view, pt(r.blob.centroid_px),
               std::max(3, cvRound(std::sqrt(r.blob.area_px / M_PI))),
               cv::Scalar(160, 160, 160), 1, cv::LINE_AA);
  const auto& blobs = f.detection.blobs;
  // Blobs of the second look in orange, the detection's in yellow.
  for (const auto& b : blobs)
    cv::circle(view, pt(b.centroid_px),
               std::max(4, cvRound(std::sqrt(b.area_px / M_PI)) + 3),
               b.found_at_prediction ? cv::Scalar(0, 140, 255) : cv::Scalar(0, 255, 255),
               b.found_at_prediction ? 2 : 1, cv::LINE_AA);
  for (const auto& u : f.match.unmatched) {
    if (u.blob < 0 || u.blob >= static_cast<int>(blobs.size())) continue;
    cv::drawMarker(view, pt(blobs[u.blob].centroid_px), cv::Scalar(0, 0, 255),
                   cv::MARKER_TILTED_CROSS, 12, 2);
  }
  if (f.has_pose()) {
    const Rigid3d& pose = f.match.best.cam_from_station;
    for (std::size_t l = 0; l < layout.landmarks.size(); ++l) {
      const auto p = Project(camera, pose * layout.landmarks[l].position_in_station_mm);
      if (p)
        cv::drawMarker(view, pt(*p), cv::Scalar(0, 255, 0), cv::MARKER_CROSS, 14, 1,
                       cv::LINE_AA);
      const int b = f.match.best.blob_of_light[l];
      if (b >= 0)
        OutlinedText(&view, std::to_string(layout.landmarks[l].id),
                     pt(blobs[b].centroid_px) + cv::Point(8, -8), 0.55,
                     cv::Scalar(255, 255, 255));
    }
    const auto origin = Project(camera, pose.translation);
    const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                     Eigen::Vector3d::UnitZ()};
    const cv::Scalar colours[3] = {cv::Scalar(0, 0, 255), cv::Scalar(0, 255, 0),
                                   cv::Scalar(255, 0, 0)};
    for (int i = 0; i < 3 && origin; ++i) {
      const auto tip = Project(camera, pose * (300.0 * axes[i]));
      if (tip) cv::arrowedLine(view, pt(*origin), pt(*tip), colours[i], 2, cv::LINE_AA);
    }
  }
  DrawStatus(&view, f);
  DrawLegend(&view, f);
  return view;
}

}  // namespace dockbench::workflow
