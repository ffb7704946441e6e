#include "dockbench/io/pose_writer.h"

#include <cmath>
#include <sstream>

#include "dockbench/io/report_format.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/status.h"

namespace dockbench::io {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json Mat(const Eigen::Matrix3d& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}

json NumberOrNull(double v) { return report_format::Number(v); }

json CovarianceJson(const PoseCovariance& c, json* sigma) {
  if (!c.valid) {
    *sigma = {{"unavailable", c.message}};
    return nullptr;
  }
  *sigma = {{"pixel_sigma_px", c.pixel_sigma_px}, {"yaw_deg", c.yaw_sigma_deg},
            {"pitch_deg", c.pitch_sigma_deg},     {"roll_deg", c.roll_sigma_deg},
            {"x_mm", c.position_sigma_mm.x()},    {"y_mm", c.position_sigma_mm.y()},
            {"z_mm", c.position_sigma_mm.z()}};
  json matrix = json::array();
  for (int r = 0; r < 6; ++r) {
    json row = json::array();
    for (int k = 0; k < 6; ++k) row.push_back(c.covariance(r, k));
    matrix.push_back(row);
  }
  return {
      {"order",
       "rotation tangent (rad, left increment about camera axes), t_cam_station (mm)"},
      {"matrix", matrix}};
}

}  // namespace

PoseRecord PoseRecordOf(const std::string& frame, const std::vector<int>& ids,
                        const std::string& solver, PoseStatus status,
                        const std::string& message) {
  PoseRecord r;
  r.frame = frame;
  r.ids = ids;
  r.solver = solver;
  r.status = PoseStatusName(status);
  r.outcome = OutcomeOf(status);
  r.ok = status == PoseStatus::kOk;
  r.inconsistent_fit = status == PoseStatus::kInconsistentFit;
  r.message = message;
  return r;
}

PoseRecord PoseRecordFromEstimate(const std::string& frame, const std::vector<int>& ids,
                                  const std::string& solver,
                                  const PoseEstimate& estimate) {
  PoseRecord r = PoseRecordOf(frame, ids, solver, estimate.status, estimate.message);
  r.candidates = estimate.candidates;
  if (estimate.ok()) {
    r.covariance = estimate.covariance;
    r.second_to_best_cost_ratio = estimate.second_to_best_cost_ratio;
    r.print_termination = !estimate.best().termination_message.empty();
  }
  return r;
}

json PoseJson(const Rigid3d& cam_from_station) {
  const YawPitchRollDeg ypr = YawPitchRollFromRotation(cam_from_station.rotation);
  const Rigid3d station_from_cam = cam_from_station.Inverse();
  return {{"t_cam_station_mm", Vec(cam_from_station.translation)},
          {"yaw_pitch_roll_deg", {ypr.yaw_deg, ypr.pitch_deg, ypr.roll_deg}},
          {"R_cam_station", Mat(cam_from_station.rotation)},
          {"camera_position_in_station_mm", Vec(station_from_cam.translation)}};
}

json PoseRecordJson(const PoseRecord& f, bool all_candidates) {
  json j = {{"frame", f.frame},
            {"status", f.status},
            {"solver", f.solver},
            {"num_points", f.ids.size()}};
  if (!f.message.empty()) j["message"] = f.message;
  // An inconsistent fit shows its pose and residuals too: what a user checks
  // the correspondences, layout or intrinsics against.
  if (f.candidates.empty() || !(f.ok || f.inconsistent_fit)) return j;
  const PoseCandidateResult& best = f.candidates[0];
  j["pose"] = PoseJson(best.cam_from_station);
  j["rms_px"] = NumberOrNull(best.rms_px);
  if (f.has_cost) j["cost"] = NumberOrNull(best.cost);
  if (f.print_termination) {
    j["iterations"] = best.iterations;
    j["termination"] = best.termination_message;
  }
  if (!best.residuals_px.empty()) {
    json res = json::object();
    for (std::size_t i = 0; i < f.ids.size() && i < best.residuals_px.size(); ++i)
      res[std::to_string(f.ids[i])] = {best.residuals_px[i].x(),
                                       best.residuals_px[i].y()};
    j["residuals_px"] = res;
  }
  if (f.covariance) {
    json sigma;
    const json covariance = CovarianceJson(*f.covariance, &sigma);
    j["sigma"] = sigma;
    if (!covariance.is_null()) j["covariance"] = covariance;
  }
  if (f.candidates.size() > 1) {
    json second = PoseJson(f.candidates[1].cam_from_station);
    second["rms_px"] = NumberOrNull(f.candidates[1].rms_px);
    j["ambiguity"] = {
        {"second_to_best_cost_ratio", NumberOrNull(f.second_to_best_cost_ratio)},
        {"second", second}};
  }
  if (all_candidates) {
    json list = json::array();
    for (const auto& candidate : f.candidates) {
      json c = PoseJson(candidate.cam_from_station);
      c["rms_px"] = NumberOrNull(candidate.rms_px);
      if (f.has_cost) c["cost"] = NumberOrNull(candidate.cost);
      list.push_back(c);
    }
    j["candidates"] = list;
  }
  return j;
}

std::string PoseCsvColumns() {
  return "frame,status,solver,num_points,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg,rms_"
         "px,"
         "sigma_x_mm,sigma_y_mm,sigma_z_mm,sigma_yaw_deg,sigma_pitch_deg,sigma_roll_deg,"
         "second_to_best_cost_ratio,message";
}

std::string PoseCsvHeader() { return PoseCsvColumns() + "\n"; }

std::string CsvQuote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string PoseCsvRow(const PoseRecord& f) {
  std::ostringstream ss;
  ss.precision(10);
  // A number, or an empty field when it is not finite: no "nan" in an output.
  auto num = [&](double v) -> std::ostringstream& {
    if (std::isfinite(v)) ss << v;
    return ss;
  };
  ss << CsvQuote(f.frame) << "," << f.status << "," << f.solver << "," << f.ids.size()
     << ",";
  if (f.ok && !f.candidates.empty()) {
    const PoseCandidateResult& best = f.candidates[0];
    const auto& t = best.cam_from_station.translation;
    const auto ypr = YawPitchRollFromRotation(best.cam_from_station.rotation);
    for (double v :
         {t.x(), t.y(), t.z(), ypr.yaw_deg, ypr.pitch_deg, ypr.roll_deg, best.rms_px})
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
    num(f.second_to_best_cost_ratio) << ",";
  } else {
    ss << ",,,,,,,,,,,,,,";
  }
  ss << CsvQuote(f.message);
  return ss.str();
}

}  // namespace dockbench::io
