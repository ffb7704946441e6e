// `dockbench pose`: poses from landmark pixels, frame by frame.
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "dockbench/pose/camera_io.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/observations_io.h"
#include "dockbench/pose/opencv_pnp.h"

namespace dockbench {
namespace {

using nlohmann::json;

struct PoseArgs {
  std::string camera_path, layout_path, pixels_path, output_path = "-", format;
  std::string solver = "dockbench";
  bool no_refine = false, no_flip = false, all_candidates = false, opencv_refine_lm = false;
  std::string loss = "none";
  double loss_scale_px = 2.0;
  double pixel_sigma_px = 0.0;
  std::vector<int> axis_pair_ids;
  std::vector<double> attitude_prior;  // pitch, roll, sigma (deg)
};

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
  json j = {{"frame", f.frame}, {"status", PoseStatusName(f.status)}, {"solver", f.solver},
            {"num_points", f.ids.size()}};
  if (!f.message.empty()) j["message"] = f.message;
  if (f.status != PoseStatus::kOk) return j;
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
      j["sigma"] = {{"pixel_sigma_px", (c.pixel_sigma_px)},
                    {"yaw_deg", (c.yaw_sigma_deg)},
                    {"pitch_deg", (c.pitch_sigma_deg)},
                    {"roll_deg", (c.roll_sigma_deg)},
                    {"x_mm", (c.position_sigma_mm.x())},
                    {"y_mm", (c.position_sigma_mm.y())},
                    {"z_mm", (c.position_sigma_mm.z())}};
      j["covariance"] = {{"order", "rotation tangent (rad, left increment about camera axes), "
                                   "t_cam_station (mm)"},
                         {"matrix", cov}};
    } else {
      j["sigma"] = {{"unavailable", c.message}};
    }
  }
  if (f.poses.size() > 1) {
    json second = PoseJson(f.poses[1]);
    second["rms_px"] = NumberOrNull(f.rms_px[1]);
    j["ambiguity"] = {{"second_to_best_cost_ratio", NumberOrNull(f.ratio)}, {"second", second}};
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
  return "frame,status,solver,num_points,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg,rms_px,"
         "sigma_x_mm,sigma_y_mm,sigma_z_mm,sigma_yaw_deg,sigma_pitch_deg,sigma_roll_deg,"
         "second_to_best_cost_ratio,message\n";
}

std::string CsvQuote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string CsvRow(const FrameResult& f) {
  std::ostringstream ss;
  ss.precision(10);
  ss << CsvQuote(f.frame) << "," << PoseStatusName(f.status) << "," << f.solver << ","
     << f.ids.size() << ",";
  if (f.status == PoseStatus::kOk) {
    const auto& t = f.poses[0].translation;
    const auto ypr = YawPitchRollFromRotation(f.poses[0].rotation);
    ss << t.x() << "," << t.y() << "," << t.z() << "," << ypr.yaw_deg << "," << ypr.pitch_deg
       << "," << ypr.roll_deg << "," << f.rms_px[0] << ",";
    if (f.covariance && f.covariance->valid) {
      const auto& c = *f.covariance;
      ss << c.position_sigma_mm.x() << "," << c.position_sigma_mm.y() << ","
         << c.position_sigma_mm.z() << "," << c.yaw_sigma_deg << "," << c.pitch_sigma_deg << ","
         << c.roll_sigma_deg << ",";
    } else {
      ss << ",,,,,,";
    }
    if (std::isfinite(f.ratio)) ss << f.ratio;
    ss << ",";
  } else {
    ss << ",,,,,,,,,,,,,,";
  }
  ss << CsvQuote(f.message) << "\n";
  return ss.str();
}

void RunPose(const PoseArgs& a, CommandContext* context) {
  std::string error;
  const auto camera = ReadCameraFile(a.camera_path, &error);
  if (!camera) throw InputError(error);
  const auto layout = ReadLayoutFile(a.layout_path, &error);
  if (!layout) throw InputError(error);
  const auto frames = ReadObservationsFile(a.pixels_path, &error);
  if (!frames) throw InputError(error);

  std::string format = a.format;
  if (format.empty()) {
    const auto dot = a.output_path.find_last_of('.');
    format = (dot != std::string::npos && a.output_path.substr(dot) == ".csv") ? "csv" : "json";
  }

  PoseEstimatorOptions options;
  options.refine = !a.no_refine;
  options.add_planar_flip_candidates = !a.no_flip;
  options.pixel_sigma_px = a.pixel_sigma_px;
  const auto loss = ParseRobustLoss(a.loss);
  if (!loss) throw InputError("--loss: unknown loss '" + a.loss + "' (none, huber, cauchy)");
  options.refine_options.loss = *loss;
  options.refine_options.loss_scale_px = a.loss_scale_px;
  if (!a.attitude_prior.empty()) {
    if (a.attitude_prior.size() != 3)
      throw InputError("--attitude-prior: expected PITCH_DEG,ROLL_DEG,SIGMA_DEG");
    options.refine_options.attitude_prior =
        AttitudePrior{a.attitude_prior[0], a.attitude_prior[1], a.attitude_prior[2]};
    if (a.pixel_sigma_px > 0.0) options.refine_options.prior_pixel_sigma_px = a.pixel_sigma_px;
  }
  if (!options.Validate(&error)) throw InputError("options: " + error);
  std::optional<OpenCvPnpMethod> opencv_method;
  if (a.solver != "dockbench") {
    if (a.solver.rfind("opencv-", 0) == 0) opencv_method = ParseOpenCvPnpMethod(a.solver.substr(7));
    if (!opencv_method)
      throw InputError("--solver: unknown solver '" + a.solver +
                       "' (dockbench, opencv-iterative, opencv-epnp, opencv-sqpnp, opencv-ippe)");
  }
  if (!a.axis_pair_ids.empty() && a.axis_pair_ids.size() != 2)
    throw InputError("--axis-pair: expected two landmark ids ID1,ID2");

  std::string output = format == "csv" ? CsvHeader() : "";
  for (const auto& frame : *frames) {
    FrameResult f;
    f.frame = frame.frame_id;
    f.ids = frame.landmark_ids;
    std::vector<Eigen::Vector3d> points;
    for (int id : frame.landmark_ids) {
      const int index = layout->IndexOf(id);
      if (index < 0)
        throw InputError(a.pixels_path + ": frame '" + frame.frame_id + "': landmark id " +
                         std::to_string(id) + " is not in layout " + a.layout_path);
      points.push_back(layout->landmarks[index].position_in_station_mm);
    }
    if (opencv_method) {
      f.solver = std::string("opencv-") + OpenCvPnpMethodName(*opencv_method) +
                 (a.opencv_refine_lm ? "+refine-lm" : "");
      const OpenCvPnpResult r =
          SolveOpenCvPnp(*camera, points, frame.pixels_px, *opencv_method, a.opencv_refine_lm);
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
      const PoseEstimate e = EstimatePose(*camera, points, frame.pixels_px, frame_options);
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
        f.termination = e.best().termination;
      }
    }
    if (format == "csv")
      output += CsvRow(f);
    else
      output += FrameJson(f, a.all_candidates).dump() + "\n";
  }
  WriteOutput(a.output_path, output, context);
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
                  "Landmark pixels: CSV (frame,id,u,v) or JSON lines")
      ->required();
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
  cmd->add_option("--pixel-sigma", args->pixel_sigma_px,
                  "Pixel noise sigma for the covariance (px); 0 estimates it from residuals");
  cmd->add_option("--attitude-prior", args->attitude_prior,
                  "Prior on the station's pitch and roll: PITCH_DEG,ROLL_DEG,SIGMA_DEG")
      ->delimiter(',')
      ->expected(3);
  cmd->callback([args, context]() { RunPose(*args, context); });
}

}  // namespace dockbench
