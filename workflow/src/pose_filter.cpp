#include "dockbench/workflow/pose_filter.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "dockbench/io/json_text.h"
#include "dockbench/lights/second_look.h"
#include "dockbench/pose/euler.h"
#include "dockbench/track/smoother.h"

namespace dockbench::workflow {
namespace {

using nlohmann::json;
constexpr double kRadToDeg = 180.0 / M_PI;

// An alternative within this (chi-square units) of the best makes a pose
// ambiguous, as the lights' matcher says it (match.h, ambiguity_chi2).
constexpr double kAmbiguityChi2 = 9.0;

json Matrix6Json(const Matrix6d& m) {
  json rows = json::array();
  for (int r = 0; r < 6; ++r) {
    json row = json::array();
    for (int c = 0; c < 6; ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

json Vector3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The 1-sigma of t_cam_station (mm) and of the rotation (deg) of a pose
// covariance in covariance.h's order, as the per-frame pose's gives them.
struct PoseSigmas {
  double position_mm = 0.0, rotation_deg = 0.0;
};
PoseSigmas SigmasOf(const Matrix6d& cov) {
  return {std::sqrt(cov.block<3, 3>(3, 3).trace()),
          kRadToDeg * std::sqrt(cov.block<3, 3>(0, 0).trace())};
}

}  // namespace

std::optional<track::TrackerOptions> TrackerOptionsOf(const PoseOptions& options,
                                                      bool by_keyword,
                                                      std::string* error) {
  const auto& table = PoseOptionTable();
  const auto flag = [&](const char* f) { return OptionName(table, f, by_keyword); };
  // Singer's parameters with another model would not act.
  const std::string singer_only = GivenOptionNames(
      table, options.given, by_keyword, [](const OptionEntry<PoseOptions>& e) {
        return e.flag.rfind("--manoeuvre-", 0) == 0;
      });
  if (options.motion_model != track::MotionModel::kSinger && !singer_only.empty()) {
    *error = singer_only + ": apply with " + flag("--motion-model") + " singer";
    return std::nullopt;
  }
  track::TrackerOptions o;
  o.accel_noise_m_s2 = options.accel_noise_m_s2;
  o.angular_accel_noise_deg_s2 = options.angular_accel_noise_deg_s2;
  o.motion_model = options.motion_model;
  o.manoeuvre_accel_m_s2 = options.manoeuvre_accel_m_s2;
  o.manoeuvre_angular_accel_deg_s2 = options.manoeuvre_angular_accel_deg_s2;
  o.manoeuvre_time_s = options.manoeuvre_time_s;
  o.max_coast_s = options.max_coast_s;
  o.layout_sigma_mm = options.layout_sigma_mm;
  o.attitude_prior = options.attitude_prior;
  // The blobs' sigmas carry the floor already when it is given: the filter
  // then adds none of its own.
  if (options.given.count("--centroid-sigma-floor"))
    o.sigma_floor_px = options.centroid_sigma_floor_px;
  std::string why;
  if (!o.Validate(&why)) {
    // The tracker names its field, which is the option's keyword (the
    // floor's is the centroid's); the user knows the flag.
    std::string field = why.substr(0, why.find(':'));
    if (field == "sigma_floor_px") field = "centroid_sigma_floor_px";
    std::string name = flag("--filter");
    for (const auto& e : table)
      if (e.keyword == field) name = by_keyword ? e.keyword : e.flag;
    *error = name + why.substr(why.find(':'));
    return std::nullopt;
  }
  return o;
}

std::optional<PoseFilter> PoseFilter::Create(const CameraModel& camera,
                                             const Layout& layout,
                                             const PoseOptions& options, int frame_stride,
                                             std::string* error, double source_fps,
                                             bool frames_have_times, bool by_keyword) {
  const auto o = TrackerOptionsOf(options, false, error);
  if (!o) return std::nullopt;
  const double fps = options.fps > 0.0 ? options.fps : source_fps;
  if (!(fps > 0.0 && fps <= 1e6) && !frames_have_times) {
    *error =
        "--filter needs --fps (the frames' rate) or --times FILE: image files carry no "
        "times";
    return std::nullopt;
  }
  auto tracker = track::Tracker::Create(camera, layout, *o, error);
  if (!tracker) return std::nullopt;
  return PoseFilter(std::move(*tracker), fps > 0.0 ? frame_stride / fps : 0.0,
                    options.pixel_sigma_px, by_keyword);
}

track::TrackStep PoseFilter::Step(const lights::FrameResult& frame,
                                  std::optional<double> time_s, const std::string& name,
                                  const cv::Mat& image) {
  Remember(name);
  track::TrackFrame f;
  const double counted = NextTime();
  f.time_s = time_s ? *time_s : counted;
  const auto& blobs = frame.detection.blobs;
  for (const lights::Blob& b : blobs) {
    track::TrackBlob t;
    t.pixel_px = b.centroid_px;
    t.sigma_px = b.centroid_sigma_px;
    f.blobs.push_back(t);
  }
  if (frame.ok()) {
    const lights::MatchResult& m = frame.match;
    const Layout& layout = tracker_.layout();
    for (std::size_t l = 0; l < layout.landmarks.size(); ++l)
      if (const int b = m.best.blob_of_light[l];
          b >= 0 && b < static_cast<int>(f.blobs.size()))
        f.blobs[b].light_id = layout.landmarks[l].id;
    f.start_pose = m.best.cam_from_station;
    if (m.estimate.covariance.valid)
      f.start_covariance = m.estimate.covariance.covariance;
  } else {
    // Ambiguous, or undecided (alternatives too far apart for one frame to
    // steer by): with no track, each pose a start hypothesis for the frames
    // after it to decide between.
    const lights::MatchResult& m = frame.match;
    if ((m.status == lights::MatchStatus::kAmbiguous ||
         m.status == lights::MatchStatus::kUndecided) &&
        !m.alternatives.empty()) {
      f.start_alternatives.push_back(m.best.cam_from_station);
      for (const lights::LightAssignment& a : m.alternatives)
        f.start_alternatives.push_back(a.cam_from_station);
    }
    if (!image.empty()) LookAtThePrediction(frame, image, f.time_s, &f.blobs);
  }
  return tracker_.Step(f);
}

void PoseFilter::LookAtThePrediction(const lights::FrameResult& frame,
                                     const cv::Mat& image, double time_s,
                                     std::vector<track::TrackBlob>* blobs) {
  if (!detector_ || !frame.detection.colour_keyed ||
      frame.detection.status != lights::DetectionStatus::kOk)
    return;
  const CameraModel& camera = tracker_.camera();
  for (const track::PredictedLight& p : tracker_.PredictLights(time_s)) {
    if (!camera.InImage(p.pixel_px)) continue;
    // Three sigmas of the prediction (the layout's error included), as the
    // pipeline's second look sizes its window.
    const double layout_px =
        camera.fx_px * tracker_.options().layout_sigma_mm / std::max(p.depth_mm, 1.0);
    const double radius_px = std::clamp(
        3.0 * std::sqrt(p.covariance.trace() + layout_px * layout_px), 8.0, 48.0);
    bool near_a_blob = false;
    for (const track::TrackBlob& b : *blobs)
      near_a_blob = near_a_blob || (b.pixel_px - p.pixel_px).norm() < radius_px;
    if (near_a_blob) continue;
    const std::optional<lights::Blob> found = lights::FindKeyedLightNear(
        image, *detector_, frame.detection, p.pixel_px, radius_px);
    if (!found) continue;
    track::TrackBlob t;
    t.pixel_px = found->centroid_px;
    t.sigma_px = found->centroid_sigma_px;
    blobs->push_back(t);
    ++looked_found_;
  }
}

std::optional<track::TrackStep> PoseFilter::Step(const io::FrameObservation& frame,
                                                 const io::PoseRecord& record,
                                                 std::string* error) {
  track::TrackFrame f;
  const double counted = NextTime();
  if (!frame.time_s && !(interval_s_ > 0.0)) {
    *error = "frame '" + frame.frame_id +
             (by_keyword_
                  ? "' has no time: give fps (the frames' rate) or times_s"
                  : "' has no time_s: give --fps (the frames' rate) or a time_s column");
    return std::nullopt;
  }
  f.time_s = frame.time_s ? *frame.time_s : counted;
  Remember(frame.frame_id);
  f.ids_given = true;
  for (std::size_t i = 0; i < frame.pixels_px.size(); ++i) {
    track::TrackBlob t;
    t.pixel_px = frame.pixels_px[i];
    t.sigma_px = pixel_sigma_px_;
    t.light_id = frame.landmark_ids[i];
    f.blobs.push_back(t);
  }
  if (record.ok && !record.candidates.empty()) {
    const double s2 = pixel_sigma_px_ * pixel_sigma_px_;
    const double best = record.candidates[0].cost;
    const bool unambiguous =
        record.candidates.size() == 1 ||
        2.0 * (record.candidates[1].cost - best) / s2 >= kAmbiguityChi2;
    if (unambiguous) {
      f.start_pose = record.candidates[0].cam_from_station;
      if (record.covariance && record.covariance->valid)
        f.start_covariance = record.covariance->covariance;
    } else {
      // The candidates as good as the best (within the same chi-square):
      // start hypotheses.
      for (const auto& c : record.candidates)
        if (2.0 * (c.cost - best) / s2 < kAmbiguityChi2)
          f.start_alternatives.push_back(c.cam_from_station);
    }
  }
  return tracker_.Step(f);
}

bool PoseFilter::KeepHistory(std::string* error) {
  auto history =
      track::TrackHistory::Open(track::StateSize(tracker_.options().motion_model), error);
  std::FILE* names = history ? std::tmpfile() : nullptr;
  if (!names) {
    if (history) *error = "no temporary file for the frames' names";
    return false;
  }
  history_ = std::make_shared<track::TrackHistory>(std::move(*history));
  names_ = std::shared_ptr<std::FILE>(names, std::fclose);
  tracker_.RecordTo(history_.get());
  return true;
}

void PoseFilter::Remember(const std::string& name) {
  if (!names_ || !names_ok_) return;
  const std::uint64_t n = name.size();
  names_ok_ = std::fwrite(&n, sizeof(n), 1, names_.get()) == 1 &&
              std::fwrite(name.data(), 1, name.size(), names_.get()) == name.size();
}

bool PoseFilter::WriteSmoothed(std::ostream& out, bool csv, std::string* error) const {
  if (!history_ || !names_ok_ || !tracker_.history_ok() ||
      std::fseek(names_.get(), 0, SEEK_SET) != 0) {
    *error = "the track's history could not be written (disk full?)";
    return false;
  }
  if (csv)
    out << "frame,time_s,status,tx_mm,ty_mm,tz_mm,yaw_deg,pitch_deg,roll_deg,"
           "position_sigma_mm,rotation_sigma_deg\n";
  bool names_read = true;
  const bool ok = track::SmoothHistory(
      *history_,
      [&](std::size_t, const std::optional<track::TrackState>& s) {
        std::uint64_t n = 0;
        std::string name;
        names_read = names_read && std::fread(&n, sizeof(n), 1, names_.get()) == 1 &&
                     n < (1u << 20);
        if (names_read) {
          name.resize(n);
          names_read = std::fread(name.data(), 1, n, names_.get()) == n;
        }
        if (!csv) {
          json j = {{"frame", name}};
          j["smoothed"] = s ? FilterStateJson(*s) : json();
          out << io::JsonText(j) << "\n";
          return;
        }
        out << io::CsvQuote(name);
        if (!s) {
          out << ",,none,,,,,,,,\n";
          return;
        }
        const Rigid3d pose = s->CamFromStation();
        const Matrix6d cov = s->CamFromStationCovariance();
        const YawPitchRollDeg ypr = YawPitchRollFromRotation(pose.rotation);
        std::ostringstream row;
        row.precision(12);
        row << "," << s->time_s << ",smoothed," << pose.translation.x() << ","
            << pose.translation.y() << "," << pose.translation.z() << "," << ypr.yaw_deg
            << "," << ypr.pitch_deg << "," << ypr.roll_deg << ","
            << SigmasOf(cov).position_mm << "," << SigmasOf(cov).rotation_deg << "\n";
        out << row.str();
      },
      error);
  if (ok && !names_read) *error = "the frames' names could not be read back";
  return ok && names_read;
}

json FilterStateJson(const track::TrackState& x) {
  json j;
  j["time_s"] = x.time_s;
  j["pose"] = io::PoseJson(x.CamFromStation());
  j["velocity_cam_mm_s"] = Vector3Json(x.v_cam_mm_s);
  j["rate_cam_deg_s"] = Vector3Json(kRadToDeg * x.w_cam_rad_s);
  // Singer's model's accelerations (its state has them; the other's not).
  if (x.size() == 18) {
    j["acceleration_cam_mm_s2"] = Vector3Json(x.a_cam_mm_s2);
    j["angular_acceleration_cam_deg_s2"] = Vector3Json(kRadToDeg * x.alpha_cam_rad_s2);
  }
  const Matrix6d cov = x.CamFromStationCovariance();
  j["covariance"] = Matrix6Json(cov);
  // The sigmas of t_cam_station and of the rotation, as the per-frame
  // pose's covariance gives them.
  j["position_sigma_mm"] = SigmasOf(cov).position_mm;
  j["rotation_sigma_deg"] = SigmasOf(cov).rotation_deg;
  return j;
}

json FilterJson(const track::TrackStep& step) {
  json j = {{"status", track::TrackStatusName(step.status)}};
  if (!step.message.empty()) j["message"] = step.message;
  if (step.has_state) {
    j.update(FilterStateJson(step.state));
    j["since_update_s"] = step.since_update_s;
  }
  if (step.nis_dof > 0) {
    j["nis"] = step.nis;
    j["nis_dof"] = step.nis_dof;
  }
  json lights = json::array();
  for (const track::LightUse& u : step.lights) {
    json l = {{"id", u.light_id},
              {"blob", u.blob},
              {"used", u.used},
              {"mahalanobis_sq", u.mahalanobis_sq},
              {"predicted", {u.predicted_px.x(), u.predicted_px.y()}}};
    lights.push_back(l);
  }
  j["lights"] = lights;
  if (!step.unassociated_blobs.empty()) j["unassociated_blobs"] = step.unassociated_blobs;
  return j;
}

std::string FilterCsvHeader() {
  return ",filter_status,filter_time_s,filter_tx_mm,filter_ty_mm,filter_tz_mm,"
         "filter_yaw_deg,filter_pitch_deg,filter_roll_deg,filter_position_sigma_mm,"
         "filter_rotation_sigma_deg,filter_nis,filter_nis_dof,filter_used_ids,"
         "filter_refused_ids";
}

std::string FilterCsvColumns(const track::TrackStep& step) {
  std::ostringstream ss;
  ss.precision(12);
  ss << "," << track::TrackStatusName(step.status);
  if (step.has_state) {
    const track::TrackState& x = step.state;
    const Rigid3d pose = x.CamFromStation();
    const Matrix6d cov = x.CamFromStationCovariance();
    const YawPitchRollDeg ypr = YawPitchRollFromRotation(pose.rotation);
    ss << "," << x.time_s << "," << pose.translation.x() << "," << pose.translation.y()
       << "," << pose.translation.z() << "," << ypr.yaw_deg << "," << ypr.pitch_deg << ","
       << ypr.roll_deg << "," << SigmasOf(cov).position_mm << ","
       << SigmasOf(cov).rotation_deg;
  } else {
    ss << ",,,,,,,,,";
  }
  ss << ",";
  if (step.nis_dof > 0)
    ss << step.nis << "," << step.nis_dof;
  else
    ss << ",";
  std::string used, refused;
  for (const track::LightUse& u : step.lights) {
    std::string& list = u.used ? used : refused;
    list += (list.empty() ? "" : ";") + std::to_string(u.light_id);
  }
  ss << "," << used << "," << refused;
  return ss.str();
}

}  // namespace dockbench::workflow
