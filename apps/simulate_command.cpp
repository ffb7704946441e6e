// `dockbench simulate`: landmark pixels of the layout seen from given poses,
// with seeded Gaussian noise. Makes the inputs of `dockbench pose` for tests,
// demos and users' own what-if runs.
#include <random>
#include <sstream>

#include "commands.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/io/observations_io.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/synthetic.h"
#include "outputs.h"

namespace dockbench {
namespace {

struct SimulateArgs {
  std::string camera_path, layout_path, output_path = "-";
  std::vector<std::string> poses;  // "yaw,pitch,roll,x,y,z"
  double sigma_px = 0.0;
  std::uint64_t seed = 1;
  bool keep_outside = false;
  std::string format = "csv";
};

void RunSimulate(const SimulateArgs& a, CommandContext* context) {
  CommandOutputs outputs("simulate", context);
  outputs.Input(a.camera_path).Input(a.layout_path).File(a.output_path, "-o").Check();
  std::string error;
  const auto camera = io::ReadCameraFile(a.camera_path, &error);
  if (!camera) throw InputError(error);
  const auto layout = io::ReadLayoutFile(a.layout_path, &error);
  if (!layout) throw InputError(error);
  NoteLayoutUnits(*layout, a.layout_path, context);
  if (!(a.sigma_px >= 0.0 && a.sigma_px <= 1000.0))
    throw InputError("--sigma: must be in [0, 1000] px");
  std::mt19937_64 rng(a.seed);
  std::vector<io::FrameObservation> frames;
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    std::vector<double> v;
    std::stringstream ss(a.poses[i]);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0' || !std::isfinite(x))
        throw InputError("--pose " + std::to_string(i + 1) + ": '" + cell +
                         "' is not a number");
      v.push_back(x);
    }
    if (v.size() != 6)
      throw InputError("--pose " + std::to_string(i + 1) +
                       ": expected YAW,PITCH,ROLL (deg),X,Y,Z (mm)");
    const double range_mm = Eigen::Vector3d(v[3], v[4], v[5]).norm();
    if (range_mm < 1.0 || range_mm > 1e8 || std::abs(v[0]) > 1e6 ||
        std::abs(v[1]) > 1e6 || std::abs(v[2]) > 1e6)
      throw InputError(
          "--pose " + std::to_string(i + 1) +
          ": the station must be 1 mm to 100 km away, angles within 1e6 deg");
    const Rigid3d pose = MakeCamFromStation({v[0], v[1], v[2]}, {v[3], v[4], v[5]});
    io::FrameObservation f;
    f.frame_id = "pose" + std::to_string(i + 1);
    for (const auto& l : layout->landmarks) {
      const auto px = Project(*camera, pose * l.position_in_station_mm);
      if (!px) continue;
      const Eigen::Vector2d noisy = AddPixelNoise({*px}, a.sigma_px, &rng)[0];
      if (!a.keep_outside && !camera->InImage(noisy)) continue;
      f.landmark_ids.push_back(l.id);
      f.pixels_px.push_back(noisy);
    }
    frames.push_back(std::move(f));
  }
  std::ostringstream header;
  header << "# dockbench simulate: camera " << a.camera_path << ", layout "
         << a.layout_path << ", sigma " << a.sigma_px << " px, seed " << a.seed << "\n";
  for (std::size_t i = 0; i < a.poses.size(); ++i)
    header << "# pose" << i + 1 << ": yaw,pitch,roll,x,y,z = " << a.poses[i] << "\n";
  if (a.format == "csv") {
    outputs.Stage(a.output_path, header.str() + io::ObservationsToCsv(frames));
    outputs.Commit();
    return;
  }
  // The `cases:` block of a ground-study file (docs/groundtest.md), with the
  // stated poses as ground truth.
  std::ostringstream yaml;
  yaml.precision(10);
  yaml << header.str() << "cases:\n";
  for (std::size_t i = 0; i < frames.size(); ++i) {
    yaml << "  - id: " << frames[i].frame_id << "\n    pixels:\n";
    for (std::size_t k = 0; k < frames[i].landmark_ids.size(); ++k)
      yaml << "      " << frames[i].landmark_ids[k] << ": [" << frames[i].pixels_px[k].x()
           << ", " << frames[i].pixels_px[k].y() << "]\n";
    std::vector<std::string> v;
    std::stringstream ss(a.poses[i]);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(cell);
    yaml << "    ground_truth:\n      yaw_pitch_roll_deg: [" << v[0] << ", " << v[1]
         << ", " << v[2] << "]\n      position_mm: [" << v[3] << ", " << v[4] << ", "
         << v[5] << "]\n";
  }
  outputs.Stage(a.output_path, yaml.str());
  outputs.Commit();
}

}  // namespace

void AddSimulateCommand(CLI::App& app, CommandContext* context) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Landmark pixels (CSV) of a layout seen from given poses, with seeded noise");
  AddOverwriteFlag(cmd, context);
  cmd->add_option("--camera", args->camera_path, "Camera intrinsics (ROS or OpenCV YAML)")
      ->required();
  cmd->add_option("--layout", args->layout_path, "Landmark layout YAML")->required();
  cmd->add_option(
         "--pose", args->poses,
         "Station pose YAW,PITCH,ROLL,X,Y,Z (deg, mm; docs/frames.md); repeatable")
      ->required();
  cmd->add_option("--sigma", args->sigma_px, "Gaussian pixel noise sigma (px)");
  cmd->add_option("--seed", args->seed, "Random seed (reported in the output)")
      ->check(SeedText());
  cmd->add_flag("--keep-outside", args->keep_outside, "Keep pixels outside the image");
  cmd->add_option(
         "--format", args->format,
         "csv (pixels for `dockbench pose`) or study-cases (a ground-study cases block)")
      ->check(CLI::IsMember({"csv", "study-cases"}));
  cmd->add_option("-o,--output", args->output_path, "Output file ('-' for stdout)");
  cmd->callback([args, context]() { RunSimulate(*args, context); });
}

}  // namespace dockbench
