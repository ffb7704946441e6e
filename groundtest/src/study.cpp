#include "dockbench/groundtest/study.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "dockbench/io/camera_io.h"
#include "dockbench/io/file_util.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/io/yaml_fields.h"
#include "dockbench/navigation/instruments.h"
#include "dockbench/peer/opencv_pnp.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/euler.h"

namespace dockbench::groundtest {
namespace {

// The rules a study's settings and truths obey, shared by the file's parser
// and CheckStudy (the studies built in memory): "" or what is wrong, without
// the field's name.
std::string NoiseLevelsProblem(const std::vector<double>& levels) {
  if (levels.empty()) return "empty";
  for (double v : levels)
    if (!(v == 0.0 || (v >= kMinPixelSigmaPx && v <= 1000.0)))
      return "sigma must be 0 or in [1e-06, 1000] px";
  return "";
}

std::string TrialsProblem(int trials) {
  return trials < 1 || trials > 10000000 ? "must be in [1, 1e7]" : "";
}

std::string AmbiguityRatioProblem(double ratio) {
  return !(ratio >= 1.0) || !std::isfinite(ratio) ? "must be >= 1" : "";
}

// The station's position in the camera frame: in front, and at a range the
// relative position error can divide by (1e-300 mm gave infinite errors).
std::string StationPositionProblem(const Eigen::Vector3d& t_cam_station_mm) {
  if (!t_cam_station_mm.allFinite() || !(t_cam_station_mm.z() > 0.0))
    return "the station is not in front of the camera (z <= 0)";
  const double range_mm = t_cam_station_mm.norm();
  if (range_mm < 1.0 || range_mm > 1e8)
    return "the station is " + std::to_string(range_mm) +
           " mm away (expected 1 mm to 100 km)";
  return "";
}

using io::yaml_util::AsFinite;
using io::yaml_util::AsFiniteList;
using io::yaml_util::AsInt;
using io::yaml_util::AsString;
using io::yaml_util::FieldError;
using io::yaml_util::HasValue;
using io::yaml_util::Required;

Eigen::Vector3d Vec3(const YAML::Node& n, const std::string& field) {
  const auto v = AsFiniteList(n, field);
  if (v.size() != 3) throw FieldError{field, "expected three numbers"};
  for (double x : v)
    if (std::abs(x) > 1e7) throw FieldError{field, "magnitude above 1e7"};
  return {v[0], v[1], v[2]};
}

navigation::CompassReading ReadCompass(const YAML::Node& n, const std::string& field) {
  io::yaml_util::RejectUnknownKeys(n, {"heading_deg", "pitch_deg", "roll_deg"}, field);
  navigation::CompassReading r;
  r.heading_deg = AsFinite(Required(n, "heading_deg", field), field + ".heading_deg");
  r.pitch_deg = AsFinite(Required(n, "pitch_deg", field), field + ".pitch_deg");
  r.roll_deg = AsFinite(Required(n, "roll_deg", field), field + ".roll_deg");
  return r;
}

navigation::GeodeticPosition ReadGeodetic(const YAML::Node& n, const std::string& field) {
  io::yaml_util::RejectUnknownKeys(n, {"latitude_deg", "longitude_deg", "height_m"},
                                   field);
  navigation::GeodeticPosition g;
  g.latitude_deg = AsFinite(Required(n, "latitude_deg", field), field + ".latitude_deg");
  g.longitude_deg =
      AsFinite(Required(n, "longitude_deg", field), field + ".longitude_deg");
  g.height_m = AsFinite(Required(n, "height_m", field), field + ".height_m");
  if (std::abs(g.latitude_deg) > 90.0)
    throw FieldError{field + ".latitude_deg", "must be in [-90, 90]"};
  return g;
}

void ReadGroundTruth(const YAML::Node& gt, const std::string& field, GroundCase* c) {
  io::yaml_util::RejectUnknownKeys(
      gt, {"yaw_pitch_roll_deg", "position_mm", "compass", "geodetic"}, field);
  std::optional<navigation::CompassReading> camera_compass;
  if (HasValue(gt, "yaw_pitch_roll_deg")) {
    const Eigen::Vector3d ypr =
        Vec3(gt["yaw_pitch_roll_deg"], field + ".yaw_pitch_roll_deg");
    c->truth_cam_from_station.rotation =
        RotationFromYawPitchRoll({ypr[0], ypr[1], ypr[2]});
    c->orientation_source = "yaw_pitch_roll";
  } else if (HasValue(gt, "compass")) {
    const YAML::Node compass = gt["compass"];
    const std::string f = field + ".compass";
    io::yaml_util::RejectUnknownKeys(compass,
                                     {"convention", "mounting", "camera", "station"}, f);
    const std::string convention =
        HasValue(compass, "convention")
            ? AsString(compass["convention"], f + ".convention")
            : "ned-zyx";
    if (!navigation::IsSupportedCompassConvention(convention))
      throw FieldError{f + ".convention",
                       "unknown convention '" + convention + "' (supported: ned-zyx)"};
    const std::string mounting = HasValue(compass, "mounting")
                                     ? AsString(compass["mounting"], f + ".mounting")
                                     : "optical";
    if (!navigation::IsSupportedMounting(mounting))
      throw FieldError{f + ".mounting",
                       "unknown mounting '" + mounting + "' (supported: optical)"};
    camera_compass = ReadCompass(Required(compass, "camera", f), f + ".camera");
    const navigation::CompassReading station =
        ReadCompass(Required(compass, "station", f), f + ".station");
    c->truth_cam_from_station.rotation =
        navigation::CamFromStationRotation(*camera_compass, station);
    c->orientation_source = "compass";
  } else {
    throw FieldError{field, "needs yaw_pitch_roll_deg or compass"};
  }
  if (HasValue(gt, "position_mm")) {
    c->truth_cam_from_station.translation =
        Vec3(gt["position_mm"], field + ".position_mm");
    c->position_source = "position_mm";
  } else if (HasValue(gt, "geodetic")) {
    const std::string f = field + ".geodetic";
    io::yaml_util::RejectUnknownKeys(gt["geodetic"], {"camera", "station"}, f);
    if (!camera_compass)
      throw FieldError{
          f, "geodetic positions need the camera compass (ground_truth.compass)"};
    const navigation::GeodeticPosition cam =
        ReadGeodetic(Required(gt["geodetic"], "camera", f), f + ".camera");
    const navigation::GeodeticPosition st =
        ReadGeodetic(Required(gt["geodetic"], "station", f), f + ".station");
    c->truth_cam_from_station.translation =
        navigation::StationInCameraMm(cam, st, *camera_compass);
    c->position_source = "geodetic";
  } else {
    throw FieldError{field, "needs position_mm or geodetic"};
  }
  if (const std::string why =
          StationPositionProblem(c->truth_cam_from_station.translation);
      !why.empty())
    throw FieldError{field, why};
}

std::string Resolve(const std::string& base_dir, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || base_dir.empty()) return path;
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

constexpr StudySolver kStudySolvers[] = {
    StudySolver::kRpnp,       StudySolver::kRpnpRefine,  StudySolver::kOpenCvIterative,
    StudySolver::kOpenCvEpnp, StudySolver::kOpenCvSqpnp, StudySolver::kOpenCvIppe};

}  // namespace

const char* StudySolverName(StudySolver solver) {
  switch (solver) {
    case StudySolver::kRpnp:
      return "rpnp";
    case StudySolver::kRpnpRefine:
      return "rpnp+refine";
    case StudySolver::kOpenCvIterative:
      return "opencv-iterative";
    case StudySolver::kOpenCvEpnp:
      return "opencv-epnp";
    case StudySolver::kOpenCvSqpnp:
      return "opencv-sqpnp";
    case StudySolver::kOpenCvIppe:
      return "opencv-ippe";
  }
  return "?";
}

std::optional<StudySolver> ParseStudySolver(const std::string& name) {
  for (StudySolver s : kStudySolvers)
    if (name == StudySolverName(s)) return s;
  return std::nullopt;
}

std::string UnknownStudySolver(const std::string& name) {
  std::string list;
  for (StudySolver s : kStudySolvers)
    list += (list.empty() ? "" : ", ") + std::string(StudySolverName(s));
  return "unknown solver '" + name + "' (" + list + ")";
}

bool CheckStudySize(const Study& study, std::string* error) {
  const long long total = static_cast<long long>(study.cases.size()) *
                          static_cast<long long>(study.settings.noise_levels_px.size()) *
                          study.settings.trials;
  if (total <= kMaxGroundTrials) return true;
  if (error)
    *error = study.path + ": trials: " + std::to_string(study.cases.size()) +
             " cases x " + std::to_string(study.settings.noise_levels_px.size()) +
             " noise levels x " + std::to_string(study.settings.trials) + " trials is " +
             std::to_string(total) + ", more than " + std::to_string(kMaxGroundTrials) +
             " (docs/groundtest.md)";
  return false;
}

bool CheckStudy(const Study& study, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  const StudySettings& s = study.settings;
  for (const auto& [field, why] :
       {std::pair<const char*, std::string>{"noise_levels_px",
                                            NoiseLevelsProblem(s.noise_levels_px)},
        {"trials", TrialsProblem(s.trials)},
        {"ambiguity_cost_ratio", AmbiguityRatioProblem(s.ambiguity_cost_ratio)}})
    if (!why.empty()) return fail(std::string(field) + ": " + why);
  if (study.cases.empty()) return fail("cases: the study has no cases");
  std::set<std::string> ids;
  for (const GroundCase& c : study.cases) {
    const std::string field = "case '" + c.id + "'";
    if (!ids.insert(c.id).second) return fail(field + ": duplicate case id");
    if (c.pixels_px.size() != study.layout.landmarks.size() ||
        c.landmark_ids.size() != c.pixels_px.size())
      return fail(field + ".pixels_px: " + std::to_string(c.pixels_px.size()) +
                  " pixels for a layout of " +
                  std::to_string(study.layout.landmarks.size()) +
                  " lights (every light of the layout must be labeled, in layout order)");
    for (std::size_t i = 0; i < c.pixels_px.size(); ++i) {
      if (c.landmark_ids[i] != study.layout.landmarks[i].id)
        return fail(field + ".ids: not the layout's ids in layout order");
      if (!c.pixels_px[i].allFinite() || !study.camera.InImage(c.pixels_px[i]))
        return fail(field + ".pixels_px: row " + std::to_string(i) +
                    " is not a pixel inside the " +
                    std::to_string(study.camera.width_px) + " x " +
                    std::to_string(study.camera.height_px) + " image");
    }
    const Rigid3d& truth = c.truth_cam_from_station;
    if (!truth.rotation.allFinite() ||
        !(truth.rotation.transpose() * truth.rotation).isIdentity(1e-9) ||
        !(truth.rotation.determinant() > 0.0))
      return fail(field + ".R_cam_station: not a rotation");
    if (const std::string why = StationPositionProblem(truth.translation); !why.empty())
      return fail(field + ".t_cam_station_mm: " + why);
  }
  if (!CheckStudySize(study, error)) return false;
  return true;
}

std::optional<Study> ReadStudyFile(const std::string& path, std::string* error) {
  const auto text = io::ReadTextFile(path, error);
  if (!text) return std::nullopt;
  return ParseStudyYaml(*text, path, std::filesystem::path(path).parent_path().string(),
                        error);
}

std::optional<Study> ParseStudyYaml(const std::string& text, const std::string& path,
                                    const std::string& base_dir, std::string* error) {
  return io::yaml_util::ParseReporting(path, error, [&]() {
    Study study;
    study.path = path;
    const YAML::Node root = io::yaml_util::LoadYaml(text);
    if (!root.IsMap()) throw FieldError{"(root)", "expected a mapping"};
    io::yaml_util::RejectUnknownKeys(
        root,
        {"camera", "layout", "noise_levels_px", "trials", "seed", "solver",
         "opencv_refine_lm", "ambiguity_cost_ratio", "cases"},
        "");
    const std::string camera_given = AsString(Required(root, "camera", ""), "camera");
    const std::string layout_given = AsString(Required(root, "layout", ""), "layout");
    study.camera_path = Resolve(base_dir, camera_given);
    study.layout_path = Resolve(base_dir, layout_given);
    // A relative path is the study file's folder's (a copied study keeps
    // its text but not its neighbours): say so when it does not resolve.
    auto relative_note = [&](const std::string& given) {
      std::error_code ec;
      return std::filesystem::path(given).is_absolute() ||
                     std::filesystem::exists(Resolve(base_dir, given), ec)
                 ? std::string()
                 : " ('" + given +
                       "' is relative to the study file's folder; a copied "
                       "study needs its paths made absolute or its files beside it)";
    };
    std::string sub_error;
    const auto camera = io::ReadCameraFile(study.camera_path, &sub_error);
    if (!camera) throw FieldError{"camera", sub_error + relative_note(camera_given)};
    const auto layout = io::ReadLayoutFile(study.layout_path, &sub_error);
    if (!layout) throw FieldError{"layout", sub_error + relative_note(layout_given)};
    study.camera = *camera;
    study.layout = *layout;

    StudySettings& s = study.settings;
    if (HasValue(root, "noise_levels_px")) {
      s.noise_levels_px = AsFiniteList(root["noise_levels_px"], "noise_levels_px");
      if (const std::string why = NoiseLevelsProblem(s.noise_levels_px); !why.empty())
        throw FieldError{"noise_levels_px", why};
    }
    if (HasValue(root, "trials")) {
      s.trials = AsInt(root["trials"], "trials");
      if (const std::string why = TrialsProblem(s.trials); !why.empty())
        throw FieldError{"trials", why};
    }
    if (HasValue(root, "seed")) s.seed = io::yaml_util::AsSeed(root["seed"], "seed");
    if (HasValue(root, "solver")) {
      const std::string name = AsString(root["solver"], "solver");
      const std::optional<StudySolver> solver = ParseStudySolver(name);
      if (!solver) throw FieldError{"solver", UnknownStudySolver(name)};
      s.solver = *solver;
    }
    if (HasValue(root, "opencv_refine_lm")) {
      try {
        s.opencv_refine_lm = root["opencv_refine_lm"].as<bool>();
      } catch (const YAML::Exception&) {
        throw FieldError{"opencv_refine_lm", "expected true or false"};
      }
    }
    if (HasValue(root, "ambiguity_cost_ratio")) {
      s.ambiguity_cost_ratio =
          AsFinite(root["ambiguity_cost_ratio"], "ambiguity_cost_ratio");
      if (const std::string why = AmbiguityRatioProblem(s.ambiguity_cost_ratio);
          !why.empty())
        throw FieldError{"ambiguity_cost_ratio", why};
    }

    const YAML::Node cases = Required(root, "cases", "");
    if (!cases.IsSequence()) throw FieldError{"cases", "expected a list"};
    if (cases.size() == 0) throw FieldError{"cases", "the study has no cases"};
    std::set<std::string> ids;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const YAML::Node item = cases[i];
      std::string field = "cases[" + std::to_string(i) + "]";
      if (!item.IsMap()) throw FieldError{field, "expected a mapping"};
      GroundCase c;
      c.id = AsString(Required(item, "id", field), field + ".id");
      io::yaml_util::RejectUnknownKeys(item, {"id", "image", "pixels", "ground_truth"},
                                       "case '" + c.id + "'");
      field = "case '" + c.id + "'";
      if (!ids.insert(c.id).second) throw FieldError{field, "duplicate case id"};
      if (HasValue(item, "image")) c.image = AsString(item["image"], field + ".image");
      const YAML::Node pixels = Required(item, "pixels", field);
      if (!pixels.IsMap())
        throw FieldError{field + ".pixels", "expected {id: [u, v], ...}"};
      std::map<int, Eigen::Vector2d> by_id;
      for (const auto& kv : pixels) {
        const std::string key = kv.first.Scalar();
        int id;
        try {
          id = kv.first.as<int>();
        } catch (const YAML::Exception&) {
          throw FieldError{field + ".pixels", "key '" + key + "' is not a landmark id"};
        }
        const std::string f = field + ".pixels." + key;
        if (study.layout.IndexOf(id) < 0)
          throw FieldError{
              f, "landmark id " + key + " is not in the layout " + study.layout_path};
        const auto uv = AsFiniteList(kv.second, f);
        if (uv.size() != 2) throw FieldError{f, "expected [u, v]"};
        const Eigen::Vector2d px(uv[0], uv[1]);
        if (!study.camera.InImage(px))
          throw FieldError{f, "pixel (" + std::to_string(uv[0]) + ", " +
                                  std::to_string(uv[1]) + ") is outside the " +
                                  std::to_string(study.camera.width_px) + " x " +
                                  std::to_string(study.camera.height_px) + " image"};
        by_id[id] = px;
      }
      std::string missing;
      for (const auto& l : study.layout.landmarks) {
        const auto it = by_id.find(l.id);
        if (it == by_id.end()) {
          missing += (missing.empty() ? "" : ", ") + std::to_string(l.id);
          continue;
        }
        c.landmark_ids.push_back(l.id);
        c.pixels_px.push_back(it->second);
      }
      if (!missing.empty())
        throw FieldError{field + ".pixels",
                         "missing landmarks " + missing +
                             " (every light of the layout must be labeled)"};
      ReadGroundTruth(Required(item, "ground_truth", field), field + ".ground_truth", &c);
      study.cases.push_back(std::move(c));
    }
    if (study.cases.size() * study.settings.noise_levels_px.size() *
            static_cast<std::size_t>(study.settings.trials) >
        static_cast<std::size_t>(kMaxGroundTrials))
      throw FieldError{"trials", "cases x noise levels x trials is more than " +
                                     std::to_string(kMaxGroundTrials) +
                                     " (docs/groundtest.md)"};
    return study;
  });
}

std::vector<std::string> StudyUnitWarnings(const Study& study) {
  std::vector<std::string> out;
  for (const auto& c : study.cases) {
    const double range_mm = c.truth_cam_from_station.translation.norm();
    if (range_mm >= 100.0) continue;
    std::ostringstream why;
    why << "case " << c.id << ": the station is " << range_mm
        << " mm from the camera: positions are read in millimetres (metres?)";
    out.push_back(why.str());
  }
  return out;
}

}  // namespace dockbench::groundtest
