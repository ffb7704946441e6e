#include "dockbench/io/camera_io.h"

#include "dockbench/io/file_util.h"
#include "dockbench/io/yaml_fields.h"

namespace dockbench::io {
namespace {

using yaml_util::FieldError;

// A matrix node is either {rows, cols, data} (ROS and OpenCV) or a flat list.
std::vector<double> ReadMatrix(const YAML::Node& node, const std::string& field,
                               int* rows, int* cols) {
  if (node.IsSequence()) {
    std::vector<double> data = yaml_util::AsFiniteList(node, field);
    *rows = 1;
    *cols = static_cast<int>(data.size());
    return data;
  }
  if (!node.IsMap()) throw FieldError{field, "expected {rows, cols, data} or a list"};
  *rows = yaml_util::AsInt(yaml_util::Required(node, "rows", field), field + ".rows");
  *cols = yaml_util::AsInt(yaml_util::Required(node, "cols", field), field + ".cols");
  std::vector<double> data =
      yaml_util::AsFiniteList(yaml_util::Required(node, "data", field), field + ".data");
  if (*rows < 0 || *cols < 0 ||
      static_cast<long>(*rows) * *cols != static_cast<long>(data.size()))
    throw FieldError{field, "rows x cols = " + std::to_string(*rows) + " x " +
                                std::to_string(*cols) + " does not match " +
                                std::to_string(data.size()) + " data entries"};
  return data;
}

std::string StripOpenCvHeader(const std::string& text) {
  // OpenCV writes "%YAML:1.0", which is not a valid YAML 1.2 directive.
  if (text.rfind("%YAML:", 0) == 0) {
    const auto eol = text.find('\n');
    return eol == std::string::npos ? std::string() : text.substr(eol + 1);
  }
  return text;
}

// A port file's `water: {salinity_ppt, temperature_c, wavelength_nm}`, which
// may stand for water_index (WaterRefractiveIndex).
void ParseWater(const YAML::Node& node, double* water_index) {
  if (!node["water"].IsDefined() || node["water"].IsNull()) return;
  if (node["water_index"].IsDefined())
    throw FieldError{"water", "give water or water_index, not both"};
  const YAML::Node w = node["water"];
  if (!w.IsMap())
    throw FieldError{"water", "expected {salinity_ppt, temperature_c, wavelength_nm}"};
  yaml_util::RejectUnknownKeys(w, {"salinity_ppt", "temperature_c", "wavelength_nm"},
                               "water");
  double salinity = 0.0, temperature = 15.0, wavelength = 550.0;
  if (w["salinity_ppt"].IsDefined())
    salinity = yaml_util::AsFinite(w["salinity_ppt"], "water.salinity_ppt");
  if (w["temperature_c"].IsDefined())
    temperature = yaml_util::AsFinite(w["temperature_c"], "water.temperature_c");
  if (w["wavelength_nm"].IsDefined())
    wavelength = yaml_util::AsFinite(w["wavelength_nm"], "water.wavelength_nm");
  std::string why;
  if (!WaterRefractiveIndex(salinity, temperature, wavelength, water_index, &why))
    throw FieldError{"water", why};
}

// dockbench's extension of both formats: the flat port in front of the
// camera (pose/flat_port.h). Only distance_mm is required.
// `prefix` names the block in errors ("flat_port." in a camera file, "" in
// a port file). A port file may give `water:` (salinity_ppt, temperature_c,
// wavelength_nm) instead of water_index.
FlatPort ParseFlatPort(const YAML::Node& node, const std::string& prefix,
                       bool allow_water) {
  const std::string block = prefix.empty() ? "" : prefix.substr(0, prefix.size() - 1);
  if (!node.IsMap())
    throw FieldError{block.empty() ? "(root)" : block, "expected a mapping"};
  std::initializer_list<const char*> keys = {
      "distance_mm", "tilt_x_deg",  "tilt_y_deg",  "glass_thickness_mm",
      "glass_index", "water_index", "inside_index"};
  std::initializer_list<const char*> keys_water = {
      "type",        "distance_mm", "tilt_x_deg",   "tilt_y_deg", "glass_thickness_mm",
      "glass_index", "water_index", "inside_index", "water"};
  yaml_util::RejectUnknownKeys(node, allow_water ? keys_water : keys, block);
  FlatPort port;
  port.distance_mm = yaml_util::AsFinite(yaml_util::Required(node, "distance_mm", block),
                                         prefix + "distance_mm");
  auto optional = [&](const char* key, double* value) {
    if (node[key].IsDefined() && !node[key].IsNull())
      *value = yaml_util::AsFinite(node[key], prefix + key);
  };
  optional("tilt_x_deg", &port.tilt_x_deg);
  optional("tilt_y_deg", &port.tilt_y_deg);
  optional("glass_thickness_mm", &port.glass_thickness_mm);
  optional("glass_index", &port.glass_index);
  optional("water_index", &port.water_index);
  optional("inside_index", &port.inside_index);
  if (allow_water) ParseWater(node, &port.water_index);
  std::string why;
  if (!port.Validate(&why)) throw FieldError{block.empty() ? "port" : block, why};
  return port;
}

// The dome port in front of the camera (pose/dome_port.h): inner_radius_mm
// and outer_radius_mm (or thickness_mm) are required; camera_offset_mm is
// [x, y, z], zero (centred) when absent.
DomePort ParseDomePort(const YAML::Node& node, const std::string& prefix,
                       bool allow_water) {
  const std::string block = prefix.empty() ? "" : prefix.substr(0, prefix.size() - 1);
  if (!node.IsMap())
    throw FieldError{block.empty() ? "(root)" : block, "expected a mapping"};
  std::initializer_list<const char*> keys = {
      "inner_radius_mm", "outer_radius_mm", "thickness_mm",    "glass_index",
      "water_index",     "inside_index",    "camera_offset_mm"};
  std::initializer_list<const char*> keys_file = {
      "type",        "inner_radius_mm", "outer_radius_mm",  "thickness_mm", "glass_index",
      "water_index", "inside_index",    "camera_offset_mm", "water"};
  yaml_util::RejectUnknownKeys(node, allow_water ? keys_file : keys, block);
  DomePort dome;
  dome.inner_radius_mm = yaml_util::AsFinite(
      yaml_util::Required(node, "inner_radius_mm", block), prefix + "inner_radius_mm");
  const bool outer = node["outer_radius_mm"].IsDefined(),
             thickness = node["thickness_mm"].IsDefined();
  if (outer == thickness)
    throw FieldError{prefix + "outer_radius_mm",
                     "give outer_radius_mm or thickness_mm (one of the two)"};
  if (outer)
    dome.outer_radius_mm =
        yaml_util::AsFinite(node["outer_radius_mm"], prefix + "outer_radius_mm");
  if (thickness)
    dome.outer_radius_mm =
        dome.inner_radius_mm +
        yaml_util::AsFinite(node["thickness_mm"], prefix + "thickness_mm");
  auto optional = [&](const char* key, double* value) {
    if (node[key].IsDefined() && !node[key].IsNull())
      *value = yaml_util::AsFinite(node[key], prefix + key);
  };
  optional("glass_index", &dome.glass_index);
  optional("water_index", &dome.water_index);
  optional("inside_index", &dome.inside_index);
  if (node["camera_offset_mm"].IsDefined() && !node["camera_offset_mm"].IsNull()) {
    const std::vector<double> v =
        yaml_util::AsFiniteList(node["camera_offset_mm"], prefix + "camera_offset_mm");
    if (v.size() != 3)
      throw FieldError{prefix + "camera_offset_mm",
                       "expected [x, y, z] (mm, camera axes)"};
    dome.camera_offset_mm = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  if (allow_water) ParseWater(node, &dome.water_index);
  std::string why;
  if (!dome.Validate(&why)) throw FieldError{block.empty() ? "port" : block, why};
  return dome;
}

void EmitFlatPort(YAML::Emitter& out, const FlatPort& p) {
  out << YAML::Key << "flat_port" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "distance_mm" << YAML::Value << p.distance_mm;
  out << YAML::Key << "tilt_x_deg" << YAML::Value << p.tilt_x_deg;
  out << YAML::Key << "tilt_y_deg" << YAML::Value << p.tilt_y_deg;
  out << YAML::Key << "glass_thickness_mm" << YAML::Value << p.glass_thickness_mm;
  out << YAML::Key << "glass_index" << YAML::Value << p.glass_index;
  out << YAML::Key << "water_index" << YAML::Value << p.water_index;
  out << YAML::Key << "inside_index" << YAML::Value << p.inside_index;
  out << YAML::EndMap;
}

void EmitDomePort(YAML::Emitter& out, const DomePort& p) {
  out << YAML::Key << "dome_port" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "inner_radius_mm" << YAML::Value << p.inner_radius_mm;
  out << YAML::Key << "outer_radius_mm" << YAML::Value << p.outer_radius_mm;
  out << YAML::Key << "glass_index" << YAML::Value << p.glass_index;
  out << YAML::Key << "water_index" << YAML::Value << p.water_index;
  out << YAML::Key << "inside_index" << YAML::Value << p.inside_index;
  out << YAML::Key << "camera_offset_mm" << YAML::Value << YAML::Flow << YAML::BeginSeq
      << p.camera_offset_mm.x() << p.camera_offset_mm.y() << p.camera_offset_mm.z()
      << YAML::EndSeq;
  out << YAML::EndMap;
}

void EmitPort(YAML::Emitter& out, const CameraModel& c) {
  if (c.flat_port) EmitFlatPort(out, *c.flat_port);
  if (c.dome_port) EmitDomePort(out, *c.dome_port);
}

CameraModel ParseCameraNode(const YAML::Node& root) {
  if (!root.IsMap()) throw FieldError{"(root)", "expected a mapping of camera fields"};
  CameraModel camera;
  if (root["camera_name"].IsDefined() && !root["camera_name"].IsNull())
    camera.name = yaml_util::AsString(root["camera_name"], "camera_name");
  camera.width_px =
      yaml_util::AsInt(yaml_util::Required(root, "image_width", ""), "image_width");
  camera.height_px =
      yaml_util::AsInt(yaml_util::Required(root, "image_height", ""), "image_height");
  int rows = 0, cols = 0;
  const std::vector<double> k = ReadMatrix(yaml_util::Required(root, "camera_matrix", ""),
                                           "camera_matrix", &rows, &cols);
  if (k.size() != 9) throw FieldError{"camera_matrix", "expected 3 x 3 = 9 entries"};
  if (k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0)
    throw FieldError{"camera_matrix", "expected [fx s cx; 0 fy cy; 0 0 1]"};
  camera.fx_px = k[0];
  camera.skew_px = k[1];
  camera.cx_px = k[2];
  camera.fy_px = k[4];
  camera.cy_px = k[5];

  std::string model_name;
  if (root["distortion_model"].IsDefined() && !root["distortion_model"].IsNull())
    model_name = yaml_util::AsString(root["distortion_model"], "distortion_model");
  std::vector<double> d;
  if (root["distortion_coefficients"].IsDefined() &&
      !root["distortion_coefficients"].IsNull())
    d = ReadMatrix(root["distortion_coefficients"], "distortion_coefficients", &rows,
                   &cols);
  if (model_name.empty()) model_name = d.empty() ? "none" : "radtan";
  if (model_name == "plumb_bob" || model_name == "rational_polynomial" ||
      model_name == "radtan") {
    camera.distortion_model = DistortionModel::kRadTan;
    if (d.size() > 8)
      throw FieldError{"distortion_coefficients", "radtan takes at most 8 coefficients"};
  } else if (model_name == "equidistant" || model_name == "fisheye") {
    camera.distortion_model = DistortionModel::kFisheye;
    if (d.size() != 4)
      throw FieldError{"distortion_coefficients", "fisheye takes exactly 4 coefficients"};
  } else if (model_name == "none") {
    camera.distortion_model = DistortionModel::kNone;
    for (double v : d)
      if (v != 0.0)
        throw FieldError{"distortion_coefficients", "non-zero with model 'none'"};
    d.clear();
  } else {
    throw FieldError{"distortion_model",
                     "unknown model '" + model_name +
                         "' (plumb_bob, rational_polynomial, equidistant, "
                         "radtan, fisheye, none)"};
  }
  camera.num_distortion = static_cast<int>(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) camera.distortion[i] = d[i];
  if (root["flat_port"].IsDefined() && !root["flat_port"].IsNull())
    camera.flat_port = ParseFlatPort(root["flat_port"], "flat_port.", false);
  if (root["dome_port"].IsDefined() && !root["dome_port"].IsNull()) {
    if (camera.flat_port)
      throw FieldError{"dome_port", "a camera has a flat_port or a dome_port, not both"};
    camera.dome_port = ParseDomePort(root["dome_port"], "dome_port.", false);
  }
  std::string why;
  if (!camera.Validate(&why)) throw FieldError{"camera", why};
  return camera;
}

// {rows, cols, data} with the data as a flow list, optionally tagged
// !!opencv-matrix as OpenCV's FileStorage writes it.
void EmitMatrix(YAML::Emitter& out, const char* key, int rows, int cols,
                const std::vector<double>& data, bool opencv) {
  out << YAML::Key << key << YAML::Value;
  if (opencv) out << YAML::SecondaryTag("opencv-matrix");
  out << YAML::BeginMap << YAML::Key << "rows" << YAML::Value << rows << YAML::Key
      << "cols" << YAML::Value << cols;
  if (opencv) out << YAML::Key << "dt" << YAML::Value << "d";
  out << YAML::Key << "data" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double v : data) out << v;
  out << YAML::EndSeq << YAML::EndMap;
}

std::vector<double> Distortion(const CameraModel& c) {
  return std::vector<double>(c.distortion.begin(),
                             c.distortion.begin() + c.num_distortion);
}

std::vector<double> KMatrix(const CameraModel& c) {
  return {c.fx_px, c.skew_px, c.cx_px, 0, c.fy_px, c.cy_px, 0, 0, 1};
}

}  // namespace

std::optional<CameraModel> ParseCameraYaml(const std::string& text,
                                           const std::string& source_name,
                                           std::string* error) {
  return yaml_util::ParseReporting(source_name, error, [&]() {
    return ParseCameraNode(yaml_util::LoadYaml(StripOpenCvHeader(text)));
  });
}

double PortDescription::WaterIndex() const {
  return dome ? dome->water_index : flat ? flat->water_index : 1.0;
}

bool PortDescription::Validate(std::string* error) const {
  if (flat.has_value() == dome.has_value()) {
    if (error) *error = "port: one of flat and dome";
    return false;
  }
  return flat ? flat->Validate(error) : dome->Validate(error);
}

void PortDescription::ApplyTo(CameraModel* camera) const {
  camera->flat_port = flat;
  camera->dome_port = dome;
}

const char* PortDescription::Kind() const { return dome ? "dome" : "flat"; }

std::optional<PortDescription> ParsePortYaml(const std::string& text,
                                             const std::string& source_name,
                                             std::string* error) {
  return yaml_util::ParseReporting(source_name, error, [&]() {
    const YAML::Node root = yaml_util::LoadYaml(text);
    if (!root.IsMap()) throw FieldError{"(root)", "expected a mapping"};
    std::string type = root["inner_radius_mm"].IsDefined() ? "dome" : "flat";
    if (root["type"].IsDefined()) type = yaml_util::AsString(root["type"], "type");
    PortDescription port;
    if (type == "flat") {
      port.flat = ParseFlatPort(root, "", true);
    } else if (type == "dome") {
      port.dome = ParseDomePort(root, "", true);
    } else {
      throw FieldError{"type", "unknown port type '" + type + "' (flat, dome)"};
    }
    return port;
  });
}

std::optional<PortDescription> ReadPortFile(const std::string& path, std::string* error) {
  const auto text = ReadTextFile(path, error);
  if (!text) return std::nullopt;
  return ParsePortYaml(*text, path, error);
}

std::optional<CameraModel> ReadCameraFile(const std::string& path, std::string* error) {
  const auto text = ReadTextFile(path, error);
  if (!text) return std::nullopt;
  return ParseCameraYaml(*text, path, error);
}

std::string CameraToRosYaml(const CameraModel& c) {
  const char* model = "plumb_bob";
  if (c.distortion_model == DistortionModel::kFisheye) model = "equidistant";
  if (c.distortion_model == DistortionModel::kRadTan && c.num_distortion > 5)
    model = "rational_polynomial";
  std::vector<double> d = Distortion(c);
  if (c.distortion_model != DistortionModel::kFisheye)
    d.resize(c.num_distortion > 5 ? 8 : 5, 0.0);
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "camera_name" << YAML::Value
      << (c.name.empty() ? std::string("camera") : c.name);
  out << YAML::Key << "image_width" << YAML::Value << c.width_px;
  out << YAML::Key << "image_height" << YAML::Value << c.height_px;
  EmitMatrix(out, "camera_matrix", 3, 3, KMatrix(c), false);
  out << YAML::Key << "distortion_model" << YAML::Value << model;
  EmitMatrix(out, "distortion_coefficients", 1, static_cast<int>(d.size()), d, false);
  EmitMatrix(out, "rectification_matrix", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1}, false);
  EmitMatrix(out, "projection_matrix", 3, 4,
             {c.fx_px, c.skew_px, c.cx_px, 0, 0, c.fy_px, c.cy_px, 0, 0, 0, 1, 0}, false);
  EmitPort(out, c);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string CameraToOpenCvYaml(const CameraModel& c) {
  const std::vector<double> d = Distortion(c);
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "image_width" << YAML::Value << c.width_px;
  out << YAML::Key << "image_height" << YAML::Value << c.height_px;
  EmitMatrix(out, "camera_matrix", 3, 3, KMatrix(c), true);
  out << YAML::Key << "distortion_model" << YAML::Value
      << DistortionModelName(c.distortion_model);
  EmitMatrix(out, "distortion_coefficients", 1, static_cast<int>(d.size()), d, true);
  EmitPort(out, c);
  out << YAML::EndMap;
  // OpenCV's own header line, which yaml-cpp would not write.
  return "%YAML:1.0\n---\n" + std::string(out.c_str()) + "\n";
}

bool WriteCameraRosYaml(const CameraModel& camera, const std::string& path,
                        std::string* error) {
  return WriteFileAtomically(path, CameraToRosYaml(camera), error);
}

}  // namespace dockbench::io
