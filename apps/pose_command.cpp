// `dockbench pose`: poses from landmark pixels, frame by frame.
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "commands.h"
#include "dockbench/calib/detect.h"
#include "dockbench/lights/frame.h"
#include "dockbench/lights/sequence_report.h"
#include "dockbench/navigation/survey.h"
#include "dockbench/pose/camera_io.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/file_util.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/observations_io.h"
#include "dockbench/pose/opencv_pnp.h"
#include "frame_source.h"
#include "outputs.h"

namespace dockbench {
namespace {

using nlohmann::json;

struct PoseArgs {
  std::string camera_path, layout_path, pixels_path, output_path = "-", format;
  // Image mode.
  std::string image_path, images_path, video_path, annotate_dir, survey_path, report_dir;
  bool no_plots = false;
  bool track = false, quiet = false;
  int frame_stride = 1;
  std::vector<int> roi;  // x, y, w, h
  std::string channel = "auto", merge = "distance", colour_key = "off", field = "frame";
  int threshold_window_px = 0;
  double threshold_percent = 15.0;
  double centroid_sigma_px = 0.0;
  double layout_sigma_mm = 0.0;
  std::string solver = "dockbench";
  bool no_refine = false, no_flip = false, all_candidates = false,
       opencv_refine_lm = false;
  std::string loss = "none";
  double loss_scale_px = 2.0;
  double pixel_sigma_px = 0.0;
  double consistency_gate = 3.09;
  std::vector<int> axis_pair_ids;
  std::vector<double> attitude_prior;  // pitch, roll, sigma (deg)
  // Whether the user gave an option (CLI11's count), so that an option of
  // the other mode is refused rather than silently ignored.
  std::function<bool(const char*)> given = [](const char*) { return false; };
};

// Options that act in one mode only. The lights pipeline (image mode)
// solves with its own assignment gate, centroid sigmas and planar check, so
// the pixel-mode solver options do not reach it; --centroid-sigma is its
// --pixel-sigma.
constexpr const char* kPixelModeOnly[] = {
    "--solver", "--opencv-refine-lm", "--axis-pair",   "--no-refine",       "--no-flip",
    "--loss",   "--loss-scale",       "--pixel-sigma", "--consistency-gate"};
constexpr const char* kImageModeOnly[] = {"--annotate",
                                          "--survey",
                                          "--track",
                                          "--roi",
                                          "--frame-stride",
                                          "--channel",
                                          "--merge",
                                          "--threshold-window",
                                          "--threshold-percent",
                                          "--centroid-sigma",
                                          "--layout-sigma",
                                          "--colour-key",
                                          "--report",
                                          "--no-plots",
                                          "--field"};

void RefuseOptionsOfTheOtherMode(const PoseArgs& a) {
  const bool pixels = !a.pixels_path.empty();
  std::string refused;
  auto collect = [&](const auto& names) {
    for (const char* name : names)
      if (a.given(name)) refused += (refused.empty() ? "" : ", ") + std::string(name);
  };
  if (pixels)
    collect(kImageModeOnly);
  else
    collect(kPixelModeOnly);
  if (refused.empty()) return;
  if (pixels)
    throw InputError(
        refused +
        ": apply to camera frames (--image, --images, --video), not to --pixels");
  throw InputError(
      refused +
      ": apply to --pixels only; with camera frames the lights pipeline solves (its "
      "pixel sigma is --centroid-sigma)");
}

json Vec(const Eigen::Vector3d& v) { return {(v.x()), (v.y()), (v.z())}; }

json Mat(const Eigen::Matrix3d& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({(m(r, 0)), (m(r, 1)), (m(r, 2))});
  return rows;
}

json PoseJson(const Rigid3d& cam_from_station) {
  const YawPitchRollDeg ypr = YawPitchRollFromRotation(cam_from_station.rotation);
  const Rigid3d station_from_cam = cam_from_station.Inverse();
  return {{"t_cam_station_mm", Vec(cam_from_station.translation)},
          {"yaw_pitch_roll_deg", {(ypr.yaw_deg), (ypr.pitch_deg), (ypr.roll_deg)}},
          {"R_cam_station", Mat(cam_from_station.rotation)},
          {"camera_position_in_station_mm", Vec(station_from_cam.translation)}};
}

json NumberOrNull(double v) { return std::isfinite(v) ? json((v)) : json(nullptr); }

struct FrameResult {
  std::string frame;
  PoseStatus status = PoseStatus::kNoSolution;
  std::string message;
  std::string solver;
  std::vector<int> ids;
  std::vector<Rigid3d> poses;  // candidates, best first
  std::vector<double> rms_px, cost;
  std::vector<std::vector<Eigen::Vector2d>> residuals;
  std::optional<PoseCovariance> covariance;
  double ratio = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;
  std::string termination;
};

json FrameJson(const FrameResult& f, bool all_candidates) {
  json j = {{"frame", f.frame},
            {"status", PoseStatusName(f.status)},
            {"solver", f.solver},
            {"num_points", f.ids.size()}};
  if (!f.message.empty()) j["message"] = f.message;
  // An inconsistent fit shows its pose and residuals too: what a user checks
  // the correspondences, layout or intrinsics against.
  if (f.status != PoseStatus::kOk &&
      (f.status != PoseStatus::kInconsistentFit || f.poses.empty()))
    return j;
  j["pose"] = PoseJson(f.poses[0]);
  j["rms_px"] = NumberOrNull(f.rms_px[0]);
  if (!f.cost.empty()) j["cost"] = NumberOrNull(f.cost[0]);
  if (!f.termination.empty()) {
    j["iterations"] = f.iterations;
    j["termination"] = f.termination;
  }
  if (!f.residuals.empty()) {
    json res = json::object();
    for (std::size_t i = 0; i < f.ids.size(); ++i)
      res[std::to_string(f.ids[i])] = {(f.residuals[0][i].x()), (f.residuals[0][i].y())};
    j["residuals_px"] = res;
  }
  if (f.covariance) {
    const auto& c = *f.covariance;
    if (c.valid) {
      json cov = json::array();
      for (int r = 0; r < 6; ++r) {
        json row = json::array();
        for (int k = 0; k < 6; ++k) row.push_back(c.covariance(r, k));
        cov.push_back(row);
      }
      j["sigma"] = {
          {"pixel_sigma_px", (c.pixel_sigma_px)}, {"yaw_deg", (c.yaw_sigma_deg)},
          {"pitch_deg", (c.pitch_sigma_deg)},     {"roll_deg", (c.roll_sigma_deg)},
          {"x_mm", (c.position_sigma_mm.x())},    {"y_mm", (c.position_sigma_mm.y())},
          {"z_mm", (c.position_sigma_mm.z())}};
      j["covariance"] = {{"order",
                          "rotation tangent (rad, left increment about camera axes), "
                          "t_cam_station (mm)"},
                         {"matrix", cov}};
    } else {
      j["sigma"] = {{"unavailable", c.message}};
    }
  }
  if (f.poses.size() > 1) {
    json second = PoseJson(f.poses[1]);
    second["rms_px"] = NumberOrNull(f.rms_px[1]);
    j["ambiguity"] = {{"second_to_best_cost_ratio", NumberOrNull(f.ratio)},
                      {"second", second}};
  }
  if (all_candidates) {
    json cands = json::array();
    for (std::size_t i = 0; i < f.poses.size(); ++i) {
      json c = PoseJson(f.poses[i]);
      c["rms_px"] = NumberOrNull(f.rms_px[i]);
      if (i < f.cost.size()) c["cost"] = NumberOrNull(f.cost[i]);
      cands.push_back(c);
    }
    j["candidates"] = cands;
  }
  return j;
}

std::string CsvHeader() {
  return "frame,status,solver,num_points,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg,rms_"
         "px,"
         "sigma_x_mm,sigma_y_mm,sigma_z_mm,sigma_yaw_deg,sigma_pitch_deg,sigma_roll_deg,"
         "second_to_best_cost_ratio,message\n";
}

std::string CsvQuote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// One CSV row without its newline; `status` overrides the solver status
// name (image mode reports the pipeline's).
std::string CsvRow(const FrameResult& f, const std::string& status = "") {
  std::ostringstream ss;
  ss.precision(10);
  // A number, or an empty field when it is not finite: no "nan" in an output.
  auto num = [&](double v) -> std::ostringstream& {
    if (std::isfinite(v)) ss << v;
    return ss;
  };
  ss << CsvQuote(f.frame) << ","
     << (status.empty() ? PoseStatusName(f.status) : status.c_str()) << "," << f.solver
     << "," << f.ids.size() << ",";
  if (f.status == PoseStatus::kOk) {
    const auto& t = f.poses[0].translation;
    const auto ypr = YawPitchRollFromRotation(f.poses[0].rotation);
    for (double v :
         {t.x(), t.y(), t.z(), ypr.yaw_deg, ypr.pitch_deg, ypr.roll_deg, f.rms_px[0]})
      num(v) << ",";
    if (f.covariance && f.covariance->valid) {
      const auto& c = *f.covariance;
      for (double v :
           {c.position_sigma_mm.x(), c.position_sigma_mm.y(), c.position_sigma_mm.z(),
            c.yaw_sigma_deg, c.pitch_sigma_deg, c.roll_sigma_deg})
        num(v) << ",";
    } else {
      ss << ",,,,,,";
    }
    num(f.ratio) << ",";
  } else {
    ss << ",,,,,,,,,,,,,,";
  }
  ss << CsvQuote(f.message);
  return ss.str();
}

// The frame drawn for a human: blobs (yellow), unmatched ones (red cross
// and reason), matched ones with their light id, the layout reprojected at
// the pose (green) and the station axes (x red, y green, z blue, 300 mm).
cv::Mat AnnotateFrame(const cv::Mat& image, const CameraModel& camera,
                      const Layout& layout, const dockbench::FrameResult& f) {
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
  const auto& blobs = f.detection.blobs;
  for (const auto& b : blobs)
    cv::circle(view, pt(b.centroid_px),
               std::max(4, cvRound(std::sqrt(b.area_px / M_PI)) + 3),
               cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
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
        cv::putText(view, std::to_string(layout.landmarks[l].id),
                    pt(blobs[b].centroid_px) + cv::Point(8, -8), cv::FONT_HERSHEY_SIMPLEX,
                    0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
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
  cv::putText(view, f.status, cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.7,
              f.has_pose() ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255), 2,
              cv::LINE_AA);
  return view;
}

void RunPoseOnImages(const PoseArgs& a, const CameraModel& camera, const Layout& layout,
                     const PoseEstimatorOptions& pose_options, const std::string& format,
                     CommandOutputs* outputs, CommandContext* context) {
  FramePipelineOptions o;
  o.detector.channel.mode = a.channel;
  o.detector.threshold.window_px = a.threshold_window_px;
  o.detector.threshold.percent = a.threshold_percent;
  if (std::string why;
      !ChooseColourKey(a.colour_key, layout, &o.detector.colour_key, &why))
    throw InputError("--colour-key: " + why);
  if (a.merge == "none")
    o.detector.merge = MergeMethod::kNone;
  else if (a.merge == "kmeans")
    o.detector.merge = MergeMethod::kKMeans;
  else if (a.merge != "distance")
    throw InputError("--merge: unknown method '" + a.merge +
                     "' (distance, kmeans, none)");
  if (!a.roi.empty()) {
    if (a.roi.size() != 4) throw InputError("--roi: expected X,Y,WIDTH,HEIGHT");
    o.detector.roi = cv::Rect(a.roi[0], a.roi[1], a.roi[2], a.roi[3]);
    if (a.roi[2] <= 0 || a.roi[3] <= 0 ||
        (o.detector.roi & cv::Rect(0, 0, camera.width_px, camera.height_px)) !=
            o.detector.roi)
      throw InputError("--roi: " + std::to_string(a.roi[2]) + "x" +
                       std::to_string(a.roi[3]) + "+" + std::to_string(a.roi[0]) + "+" +
                       std::to_string(a.roi[1]) + " is not inside the " +
                       std::to_string(camera.width_px) + "x" +
                       std::to_string(camera.height_px) + " image");
  }
  o.match.centroid_sigma_px = a.centroid_sigma_px;
  o.match.layout_sigma_mm = a.layout_sigma_mm;
  o.match.attitude_prior = pose_options.refine_options.attitude_prior;
  o.track = a.track;
  if (a.frame_stride < 1) throw InputError("--frame-stride: must be >= 1");
  std::string error;
  // Interlaced video: one field, with the camera of that field.
  const int field_parity = a.field == "even" ? 0 : a.field == "odd" ? 1 : -1;
  const CameraModel pipeline_camera =
      field_parity >= 0 ? FieldCamera(camera, field_parity) : camera;
  auto pipeline = FramePipeline::Create(pipeline_camera, layout, o, &error);
  if (!pipeline) throw InputError(error);
  std::optional<StationSurvey> survey;
  if (!a.survey_path.empty()) {
    survey = ReadStationSurveyFile(a.survey_path, &error);
    if (!survey) throw InputError(error);
  }
  FrameSource source(a.image_path, a.images_path, a.video_path, a.frame_stride);
  std::string output;
  if (format == "csv")
    output = CsvHeader().substr(0, CsvHeader().size() - 1) +
             ",num_blobs,matched_ids,unmatched_blobs,tracking,latitude_deg,longitude_deg,"
             "depth_m,"
             "north_m,east_m,down_m\n";
  const bool progress = !a.quiet && ::isatty(STDERR_FILENO);
  std::string id, annotate_staging;  // made at the first annotated frame
  std::vector<SequenceFrame> sequence;
  cv::Mat image;
  int count = 0;
  while (source.Next(&id, &image, &error)) {
    ++count;
    if (progress)
      *context->err << "\rframe " << count
                    << (source.total() > 0 ? "/" + std::to_string(source.total()) : "")
                    << std::flush;
    if (!error.empty() && !a.image_path.empty()) throw InputError(error);
    dockbench::FrameResult lf;
    if (error.empty()) {
      if (field_parity >= 0 && !image.empty() && image.rows == camera.height_px)
        image = ExtractField(image, field_parity);
      lf = pipeline->Process(image);
    } else {
      lf.status = "invalid_image";
      lf.message = error;
    }
    if (!a.report_dir.empty()) sequence.push_back(SequenceFrameFrom(id, lf));
    FrameResult f;
    f.frame = id;
    f.solver = "dockbench-lights";
    f.message = lf.message;
    f.status = lf.has_pose() ? PoseStatus::kOk : PoseStatus::kNoSolution;
    std::vector<int> matched_ids;
    if (lf.has_pose()) {
      for (std::size_t l = 0; l < layout.landmarks.size(); ++l)
        if (lf.match.best.blob_of_light[l] >= 0)
          matched_ids.push_back(layout.landmarks[l].id);
      f.ids = matched_ids;
      for (const auto& c : lf.match.estimate.candidates) {
        f.poses.push_back(c.cam_from_station);
        f.rms_px.push_back(c.rms_px);
        f.cost.push_back(c.cost);
        f.residuals.push_back(c.residuals_px);
      }
      f.covariance = lf.match.estimate.covariance;
      f.ratio = lf.match.estimate.second_to_best_cost_ratio;
    }
    std::optional<NavigationFix> fix;
    if (survey && lf.has_pose())
      fix = CameraNavigationFix(*survey, f.poses[0].Inverse().translation);
    if (format == "csv") {
      std::ostringstream ss;
      ss.precision(12);
      ss << CsvRow(f, lf.status) << "," << lf.detection.blobs.size() << ",";
      for (std::size_t i = 0; i < matched_ids.size(); ++i)
        ss << (i ? ";" : "") << matched_ids[i];
      ss << "," << lf.match.unmatched.size() << "," << lf.tracking;
      if (fix)
        ss << "," << fix->latitude_deg << "," << fix->longitude_deg << "," << fix->depth_m
           << "," << fix->ned_from_station_m.x() << "," << fix->ned_from_station_m.y()
           << "," << fix->ned_from_station_m.z();
      else
        ss << ",,,,,,";
      output += ss.str() + "\n";
    } else {
      json j = FrameJson(f, a.all_candidates);
      j["status"] = lf.status;
      j["detection"] = {{"status", DetectionStatusName(lf.detection.status)},
                        {"blobs", lf.detection.blobs.size()},
                        {"components", lf.detection.components},
                        {"rejected", lf.detection.rejected.size()},
                        {"colour_keyed", lf.detection.colour_keyed}};
      j["time_ms"] = {{"detect", lf.detect_ms}, {"match", lf.match_ms}};
      // What was measured, so a user can check an identity against the image.
      auto blob_json = [&](int index, json entry) {
        if (index < 0 || index >= static_cast<int>(lf.detection.blobs.size()))
          return entry;
        const Blob& b = lf.detection.blobs[index];
        entry["pixel"] = {b.centroid_px.x(), b.centroid_px.y()};
        entry["sigma_px"] = b.centroid_sigma_px;
        entry["area_px"] = b.area_px;
        if (b.border_cut) entry["border_cut"] = true;
        return entry;
      };
      json unmatched = json::array();
      for (const auto& u : lf.match.unmatched)
        unmatched.push_back(blob_json(u.blob, {{"blob", u.blob}, {"reason", u.reason}}));
      j["unmatched_blobs"] = unmatched;
      if (lf.has_pose()) {
        j["matched_ids"] = matched_ids;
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
          json alts = json::array();
          for (const auto& alt : lf.match.alternatives) {
            json p = PoseJson(alt.cam_from_station);
            p["score_minus_best"] = alt.score - lf.match.best.score;
            alts.push_back(p);
          }
          j["assignment"]["alternatives"] = alts;
        }
      }
      if (a.track) j["tracking"] = lf.tracking;
      if (fix)
        j["navigation"] = {{"latitude_deg", fix->latitude_deg},
                           {"longitude_deg", fix->longitude_deg},
                           {"depth_m", fix->depth_m},
                           {"ned_from_station_m",
                            {fix->ned_from_station_m.x(), fix->ned_from_station_m.y(),
                             fix->ned_from_station_m.z()}}};
      output += j.dump() + "\n";
    }
    if (!a.annotate_dir.empty() && !image.empty()) {
      std::vector<unsigned char> png;
      cv::imencode(".png", AnnotateFrame(image, pipeline_camera, layout, lf), png);
      std::string name =
          a.video_path.empty() ? std::filesystem::path(id).stem().string() : id;
      for (char& c : name)
        if (c == '/' || c == ':') c = '_';
      if (annotate_staging.empty())
        annotate_staging = outputs->StagingFolder(a.annotate_dir);
      const std::string path =
          (std::filesystem::path(annotate_staging) / (name + ".png")).string();
      std::ofstream file(path, std::ios::binary);
      file.write(reinterpret_cast<const char*>(png.data()),
                 static_cast<std::streamsize>(png.size()));
      if (!file.flush())
        throw InputError(a.annotate_dir + ": cannot write " + name + ".png (disk full?)");
    }
  }
  if (progress) *context->err << "\n";
  if (count == 0)
    throw InputError((a.video_path.empty() ? a.images_path : a.video_path) +
                     ": no frame could be read (not a video OpenCV can decode?)");
  outputs->Stage(a.output_path, output);
  if (!a.report_dir.empty()) {
    const std::string title =
        "Pose track: " + (a.video_path.empty() ? a.images_path : a.video_path);
    if (!FillSequenceReport(outputs->StagingFolder(a.report_dir), title, sequence,
                            !a.no_plots, &error))
      throw RunError("--report: " + error);
  }
  outputs->Commit();
}

void RunPose(const PoseArgs& a, CommandContext* context) {
  CommandOutputs outputs("pose", context);
  for (const auto* input : {&a.camera_path, &a.layout_path, &a.pixels_path, &a.image_path,
                            &a.video_path, &a.survey_path})
    outputs.Input(*input);
  outputs.Images(a.images_path);
  outputs.File(a.output_path, "-o")
      .Folder(a.annotate_dir, "--annotate")
      .Folder(a.report_dir, "--report")
      .Check();
  std::string error;
  const auto camera = ReadCameraFile(a.camera_path, &error);
  if (!camera) throw InputError(error);
  const auto layout = ReadLayoutFile(a.layout_path, &error);
  if (!layout) throw InputError(error);
  const int sources = !a.pixels_path.empty() + !a.image_path.empty() +
                      !a.images_path.empty() + !a.video_path.empty();
  if (sources != 1)
    throw InputError("give exactly one of --pixels, --image, --images, --video");
  RefuseOptionsOfTheOtherMode(a);

  std::string format = a.format;
  if (format.empty()) {
    const auto dot = a.output_path.find_last_of('.');
    format = (dot != std::string::npos && a.output_path.substr(dot) == ".csv") ? "csv"
                                                                               : "json";
  }

  PoseEstimatorOptions options;
  options.refine = !a.no_refine;
  options.add_planar_flip_candidates = !a.no_flip;
  options.pixel_sigma_px = a.pixel_sigma_px;
  options.consistency_gate_sigmas = a.consistency_gate;
  const auto loss = ParseRobustLoss(a.loss);
  if (!loss)
    throw InputError("--loss: unknown loss '" + a.loss + "' (none, huber, cauchy)");
  options.refine_options.loss = *loss;
  options.refine_options.loss_scale_px = a.loss_scale_px;
  if (!a.attitude_prior.empty()) {
    if (a.attitude_prior.size() != 3)
      throw InputError("--attitude-prior: expected PITCH_DEG,ROLL_DEG,SIGMA_DEG");
    options.refine_options.attitude_prior =
        AttitudePrior{a.attitude_prior[0], a.attitude_prior[1], a.attitude_prior[2]};
    if (a.pixel_sigma_px > 0.0)
      options.refine_options.prior_pixel_sigma_px = a.pixel_sigma_px;
  }
  if (!options.Validate(&error)) throw InputError("options: " + error);
  std::optional<OpenCvPnpMethod> opencv_method;
  if (a.solver != "dockbench") {
    if (a.solver.rfind("opencv-", 0) == 0)
      opencv_method = ParseOpenCvPnpMethod(a.solver.substr(7));
    if (!opencv_method)
      throw InputError(
          "--solver: unknown solver '" + a.solver +
          "' (dockbench, opencv-iterative, opencv-epnp, opencv-sqpnp, opencv-ippe)");
  }
  if (!a.axis_pair_ids.empty() && a.axis_pair_ids.size() != 2)
    throw InputError("--axis-pair: expected two landmark ids ID1,ID2");
  if (a.pixels_path.empty()) {
    RunPoseOnImages(a, *camera, *layout, options, format, &outputs, context);
    return;
  }
  const auto frames = ReadObservationsFile(a.pixels_path, &error);
  if (!frames) throw InputError(error);

  std::string output = format == "csv" ? CsvHeader() : "";
  for (const auto& frame : *frames) {
    FrameResult f;
    f.frame = frame.frame_id;
    f.ids = frame.landmark_ids;
    std::vector<Eigen::Vector3d> points;
    for (int id : frame.landmark_ids) {
      const int index = layout->IndexOf(id);
      if (index < 0)
        throw InputError(a.pixels_path + ": frame '" + frame.frame_id +
                         "': landmark id " + std::to_string(id) + " is not in layout " +
                         a.layout_path);
      points.push_back(layout->landmarks[index].position_in_station_mm);
    }
    if (opencv_method) {
      f.solver = std::string("opencv-") + OpenCvPnpMethodName(*opencv_method) +
                 (a.opencv_refine_lm ? "+refine-lm" : "");
      const OpenCvPnpResult r = SolveOpenCvPnp(*camera, points, frame.pixels_px,
                                               *opencv_method, a.opencv_refine_lm);
      f.status = r.status;
      f.message = r.message;
      f.poses = r.solutions;
      f.rms_px = r.rms_px;
    } else {
      f.solver = options.refine ? "dockbench-rpnp+refine" : "dockbench-rpnp";
      PoseEstimatorOptions frame_options = options;
      if (!a.axis_pair_ids.empty()) {
        int i1 = -1, i2 = -1;
        for (std::size_t i = 0; i < frame.landmark_ids.size(); ++i) {
          if (frame.landmark_ids[i] == a.axis_pair_ids[0]) i1 = static_cast<int>(i);
          if (frame.landmark_ids[i] == a.axis_pair_ids[1]) i2 = static_cast<int>(i);
        }
        if (i1 < 0 || i2 < 0)
          throw InputError("--axis-pair: landmark ids not both observed in frame '" +
                           frame.frame_id + "'");
        frame_options.rpnp.forced_axis_pair = std::make_pair(i1, i2);
      }
      const PoseEstimate e =
          EstimatePose(*camera, points, frame.pixels_px, frame_options);
      f.status = e.status;
      f.message = e.message;
      for (const auto& c : e.candidates) {
        f.poses.push_back(c.cam_from_station);
        f.rms_px.push_back(c.rms_px);
        f.cost.push_back(c.cost);
        f.residuals.push_back(c.residuals_px);
      }
      if (e.ok()) {
        f.covariance = e.covariance;
        f.ratio = e.second_to_best_cost_ratio;
        f.iterations = e.best().iterations;
        f.termination = e.best().termination_message;
      }
    }
    if (format == "csv")
      output += CsvRow(f) + "\n";
    else
      output += FrameJson(f, a.all_candidates).dump() + "\n";
  }
  outputs.Stage(a.output_path, output);
  outputs.Commit();
}

}  // namespace

void AddPoseCommand(CLI::App& app, CommandContext* context) {
  auto args = std::make_shared<PoseArgs>();
  CLI::App* cmd = app.add_subcommand(
      "pose", "Estimate the station pose from landmark pixels (RPnP + Ceres refinement)");
  cmd->add_option("--camera", args->camera_path, "Camera intrinsics (ROS or OpenCV YAML)")
      ->required();
  cmd->add_option("--layout", args->layout_path, "Landmark layout YAML")->required();
  cmd->add_option("--pixels", args->pixels_path,
                  "Landmark pixels: CSV (frame,id,u,v) or JSON lines");
  cmd->add_option("--image", args->image_path,
                  "One image: detect the lights, match, pose");
  cmd->add_option("--images", args->images_path,
                  "A folder or glob of images, in name order");
  cmd->add_option("--video", args->video_path, "A video file (OpenCV VideoCapture)");
  cmd->add_option("--frame-stride", args->frame_stride,
                  "With --video: use every Nth frame");
  cmd->add_option(
      "--annotate", args->annotate_dir,
      "Write each frame with blobs, assignment, reprojection and axes drawn to DIR");
  cmd->add_option("--report", args->report_dir,
                  "Write a sequence report to DIR: statuses, lights used, residuals, "
                  "time, the pose track "
                  "(track.csv, track.png) and its frame-to-frame jumps");
  cmd->add_flag("--no-plots", args->no_plots, "With --report: do not run gnuplot");
  cmd->add_option(
      "--survey", args->survey_path,
      "Station survey YAML (latitude, longitude, depth, heading): add the camera's "
      "navigation fix");
  cmd->add_flag("--track", args->track,
                "Seed each frame's correspondence with the previous frame's pose");
  cmd->add_option("--roi", args->roi,
                  "Region of interest X,Y,WIDTH,HEIGHT (e.g. a detector's box)")
      ->delimiter(',')
      ->expected(4);
  cmd->add_option("--channel", args->channel,
                  "auto, gray, blue, green, red, max, weights");
  cmd->add_option("--colour-key", args->colour_key,
                  "Find lights by colour instead of the adaptive threshold: saturated "
                  "light channel well above the "
                  "weakest other (for LEDs beside white structure); off, layout (the "
                  "layout's light colour), blue, "
                  "green, red")
      ->check(CLI::IsMember({"off", "layout", "blue", "green", "red"}));
  cmd->add_option("--field", args->field,
                  "Interlaced video: detect and pose on one field (even or odd rows) "
                  "with that field's camera "
                  "(fy and cy halved); pixels in the output are field pixels")
      ->check(CLI::IsMember({"frame", "even", "odd"}));
  cmd->add_option("--threshold-window", args->threshold_window_px,
                  "Bradley-Roth window (px); 0: image size / 8");
  cmd->add_option("--threshold-percent", args->threshold_percent,
                  "Bradley-Roth percentage");
  cmd->add_option("--merge", args->merge,
                  "Blob merging: distance, kmeans (the paper's), none");
  cmd->add_option("--centroid-sigma", args->centroid_sigma_px,
                  "Centroid sigma for the covariance (px); 0: each blob's own estimate");
  cmd->add_option("--layout-sigma", args->layout_sigma_mm,
                  "How well the layout is known (mm, 1-sigma per light): widens the "
                  "correspondence gate by its "
                  "pixel equivalent at each light's depth; 0: exact")
      ->check(CLI::Range(0.0, 1e4));
  cmd->add_flag("-q,--quiet", args->quiet, "No progress display");
  cmd->add_option("-o,--output", args->output_path, "Output file ('-' for stdout)");
  cmd->add_option("--format", args->format, "json (one object per line) or csv")
      ->check(CLI::IsMember({"json", "csv"}));
  cmd->add_option("--solver", args->solver,
                  "dockbench, opencv-iterative, opencv-epnp, opencv-sqpnp, opencv-ippe");
  cmd->add_flag("--opencv-refine-lm", args->opencv_refine_lm,
                "With an OpenCV solver: follow it with solvePnPRefineLM");
  cmd->add_flag("--no-refine", args->no_refine, "RPnP only, no least-squares refinement");
  cmd->add_flag("--no-flip", args->no_flip,
                "Do not add the mirrored planar-ambiguity candidates");
  cmd->add_option("--loss", args->loss, "Robust loss: none, huber, cauchy");
  cmd->add_option("--loss-scale", args->loss_scale_px, "Robust loss scale (px)");
  cmd->add_flag("--all-candidates", args->all_candidates, "List every refined candidate");
  cmd->add_option("--axis-pair", args->axis_pair_ids,
                  "Force RPnP's rotation-axis pair: two landmark ids")
      ->delimiter(',')
      ->expected(2);
  cmd->add_option(
      "--pixel-sigma", args->pixel_sigma_px,
      "Pixel noise sigma for the covariance (px); 0 estimates it from residuals");
  cmd->add_option("--consistency-gate", args->consistency_gate,
                  "A fit whose chi-square (residuals over --pixel-sigma, or 2 px when "
                  "none is given) exceeds "
                  "the chi-square quantile at this many normal sigmas is "
                  "'inconsistent_fit', not 'ok' "
                  "(3.09: 0.1 % of consistent fits; 0: off)");
  cmd->add_option("--attitude-prior", args->attitude_prior,
                  "Prior on the station's pitch and roll: PITCH_DEG,ROLL_DEG,SIGMA_DEG")
      ->delimiter(',')
      ->expected(3);
  args->given = [cmd](const char* name) { return cmd->count(name) > 0; };
  cmd->callback([args, context]() { RunPose(*args, context); });
}

}  // namespace dockbench
