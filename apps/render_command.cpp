// `dockbench render`: synthetic frames of the station (render/), with the
// true light pixels as a `--pixels` CSV; `dockbench robustness`: the image
// pipeline's robustness table on rendered frames.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "commands.h"
#include "dockbench/groundtest/robustness.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/io/file_util.h"
#include "dockbench/io/image_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/synthetic.h"
#include "dockbench/render/render.h"
#include "dockbench/render/trajectory.h"
#include "outputs.h"

namespace dockbench {
namespace {

struct RenderArgs {
  std::string camera_path, layout_path, out_dir, water = "clear";
  std::vector<double> pose;        // yaw, pitch, roll (deg), x, y, z (mm)
  std::vector<double> approach;    // from_m, to_m, frames
  std::vector<double> trajectory;  // from_m, to_m, speed_m_s, fps
  std::vector<double> buffeting;   // accel_m_s2, angular_deg_s2
  double oscillation = 1.0;        // scale of the trajectory's oscillation
  std::vector<double> rim;         // inner_mm, outer_mm[, brightness]
  double surface_mm = 0.0, ripple_px = 0.0, blur = 0.0, hsv = 1.0, gamma = 1.0,
         illumination = 0.0, saturation_spill = 0.0;
  int lamps = 0, bit_depth = 8, supersample = render::RenderOptions{}.supersample;
  bool gray = false;
  std::uint64_t seed = 1;
};

render::RenderOptions MakeRenderOptions(const RenderArgs& a) {
  render::RenderOptions o;
  const auto water = render::WaterTypeByName(a.water);
  if (!water)
    throw InputError("--water: unknown water type '" + a.water + "' (" +
                     render::WaterTypeNames() + ")");
  o.water = *water;
  if (a.ripple_px != 0.0 && a.surface_mm == 0.0)
    throw InputError("--ripple: needs --surface (the reflection it ripples)");
  if (a.surface_mm != 0.0) {
    o.surface = render::WaterSurface{};
    o.surface->height_above_station_mm = a.surface_mm;
    o.surface->ripple_px = a.ripple_px;
  }
  if (!a.rim.empty()) {
    if (a.rim.size() != 2 && a.rim.size() != 3)
      throw InputError(
          "--rim: expected INNER_MM,OUTER_MM or INNER_MM,OUTER_MM,BRIGHTNESS");
    o.rim.inner_radius_mm = a.rim[0];
    o.rim.outer_radius_mm = a.rim[1];
    if (a.rim.size() == 3) o.rim.brightness = a.rim[2];
    if (!(o.rim.outer_radius_mm > 0.0))
      throw InputError("--rim: the outer radius must be > 0 mm");
  }
  o.saturation_spill = a.saturation_spill;
  o.random_lamps = a.lamps;
  o.bit_depth = a.bit_depth;
  o.supersample = a.supersample;
  o.colour = !a.gray;
  o.seed = a.seed;
  o.deformation.blur_sigma_px = a.blur;
  o.deformation.hsv_scale = a.hsv;
  o.deformation.gamma = a.gamma;
  o.deformation.illumination_strength = a.illumination;
  std::string error;
  if (!o.Validate(&error)) {
    // Said by the flag the user gave, not the library's field.
    if (error.rfind("rim", 0) == 0) throw InputError("--rim: " + error);
    if (error.rfind("saturation_spill", 0) == 0)
      throw InputError("--saturation-spill: " + error);
    if (error.rfind("supersample", 0) == 0) throw InputError("--" + error);
    throw InputError(error);
  }
  return o;
}

void AddRenderFlags(CLI::App* cmd, RenderArgs* a) {
  cmd->add_option("--water", a->water,
                  std::string("Water type: ") + render::WaterTypeNames());
  cmd->add_option(
      "--surface", a->surface_mm,
      "Water surface this far above the station origin (mm): adds its reflection");
  cmd->add_option("--ripple", a->ripple_px, "Ripple of the reflection (px sigma)");
  cmd->add_option("--lamps", a->lamps, "This many extra lamps at random places");
  cmd->add_option(
         "--rim", a->rim,
         "A white ring in the station's plane between INNER_MM,OUTER_MM "
         "(,BRIGHTNESS, default 0.95 of full scale): the funnel's rim beside the "
         "lights (docs/lights.md)")
      ->delimiter(',')
      ->expected(2, 3);
  cmd->add_option(
      "--saturation-spill", a->saturation_spill,
      "Fraction [0, 1] of a channel's light above full scale spilled into the "
      "others, as a real sensor whitens an LED's clipped core (default 0: a "
      "pure colour)");
  cmd->add_option("--bit-depth", a->bit_depth, "8 or 16");
  cmd->add_option("--supersample", a->supersample,
                  "Samples per pixel and axis where a light's disc varies (1-16, default "
                  "4): each pixel integrates the disc through the optics' PSF, smooth "
                  "enough that 4 are exact to 1e-4 (docs/lights.md, \"The renderer's "
                  "blur\")");
  cmd->add_flag("--gray", a->gray, "One gray channel instead of BGR");
  cmd->add_option("--blur", a->blur, "Gaussian blur sigma (px)");
  cmd->add_option("--hsv", a->hsv, "HSV saturation/value scale (0.5-1)");
  cmd->add_option("--gamma", a->gamma, "Gamma (0.2-3.5)");
  cmd->add_option("--illumination", a->illumination,
                  "Non-uniform illumination strength [0, 1)");
  cmd->add_option("--seed", a->seed, "Seed of the noise, lamps, ripples and buffeting")
      ->check(SeedText());
}

void RunRender(const RenderArgs& a, CommandContext* context) {
  CommandOutputs outputs("render", context);
  outputs.Input(a.camera_path).Input(a.layout_path).Folder(a.out_dir, "-o").Check();
  std::string error;
  const auto camera = io::ReadCameraFile(a.camera_path, &error);
  if (!camera) throw InputError(error);
  const auto layout = io::ReadLayoutFile(a.layout_path, &error);
  if (!layout) throw InputError(error);
  NoteLayoutUnits(*layout, a.layout_path, context);
  render::RenderOptions o = MakeRenderOptions(a);
  std::vector<Rigid3d> poses;
  std::vector<double> times_s;  // with --trajectory
  if (!a.pose.empty() + !a.approach.empty() + !a.trajectory.empty() != 1)
    throw InputError("give exactly one of --pose, --approach, --trajectory");
  if (!a.buffeting.empty() && a.trajectory.empty())
    throw InputError("--buffeting: needs --trajectory (the approach it buffets)");
  if (a.oscillation != 1.0 && a.trajectory.empty())
    throw InputError("--oscillation: needs --trajectory (the approach it scales)");
  if (!(std::isfinite(a.oscillation) && a.oscillation >= 0.0 && a.oscillation <= 10.0))
    throw InputError("--oscillation: a scale in [0, 10]");
  if (!a.trajectory.empty()) {
    render::DockingTrajectory d;
    if (a.trajectory.size() != 4)
      throw InputError("--trajectory: expected FROM_M,TO_M,SPEED_M_S,FPS");
    d.from_m = a.trajectory[0];
    d.to_m = a.trajectory[1];
    d.speed_m_s = a.trajectory[2];
    d.fps = a.trajectory[3];
    d.ScaleOscillation(a.oscillation);
    if (!a.buffeting.empty()) {
      d.buffeting_accel_m_s2 = a.buffeting[0];
      d.buffeting_angular_deg_s2 = a.buffeting[1];
      d.seed = a.seed;
    }
    if (!d.Validate(&error))
      throw InputError(
          (error.rfind("buffeting", 0) == 0 ? "--buffeting: " : "--trajectory: ") +
          error);
    for (const render::TimedPose& p : render::DockingApproach(d)) {
      poses.push_back(p.cam_from_station);
      times_s.push_back(p.time_s);
    }
  } else if (!a.pose.empty()) {
    if (a.pose.size() != 6)
      throw InputError("--pose: expected YAW,PITCH,ROLL (deg),X,Y,Z (mm)");
    for (double v : a.pose)
      if (!std::isfinite(v)) throw InputError("--pose: values must be finite");
    poses.push_back(MakeCamFromStation({a.pose[0], a.pose[1], a.pose[2]},
                                       {a.pose[3], a.pose[4], a.pose[5]}));
  } else {
    if (a.approach.size() != 3 ||
        !(a.approach[0] > 0 && a.approach[1] > 0 && a.approach[2] >= 1 &&
          a.approach[2] <= 100000 && std::isfinite(a.approach[0]) &&
          std::isfinite(a.approach[1])))
      throw InputError(
          "--approach: expected FROM_M,TO_M,FRAMES (positive, at most 100000 frames)");
    poses = groundtest::ApproachPoses(a.approach[0] * 1000.0, a.approach[1] * 1000.0,
                                      static_cast<int>(a.approach[2]));
  }
  // Each frame is rendered and written straight into the staging folder, so
  // a long sequence is never held in memory; the folder replaces the output
  // at the end, so an interrupted run leaves no half-written sequence.
  const std::filesystem::path dir(outputs.StagingFolder(a.out_dir));
  std::ostringstream truth, poses_csv;
  truth.precision(10);
  poses_csv.precision(12);
  // With a trajectory each frame's time, which `pose --pixels --filter`
  // tracks by.
  const bool timed = !times_s.empty();
  truth << "frame,id,u,v" << (timed ? ",time_s" : "") << "\n";
  poses_csv << "frame,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg"
            << (timed ? ",time_s" : "") << "\n";
  for (std::size_t i = 0; i < poses.size(); ++i) {
    render::RenderOptions frame_options = o;
    frame_options.seed = DeriveSeed(o.seed, i);
    const render::RenderedFrame f =
        render::RenderStation(*camera, *layout, poses[i], frame_options, &error);
    if (f.image.empty()) throw InputError(error);
    char name[32];
    std::snprintf(name, sizeof(name), "frame%05zu.png", i);
    if (!io::WriteImageFile((dir / name).string(), f.image, &error))
      throw InputError(a.out_dir + ": cannot write " + name + " (" + error + ")");
    for (const auto& l : f.lights)
      if (l.visible()) {
        truth << name << "," << l.id << "," << l.pixel.x() << "," << l.pixel.y();
        if (timed) truth << "," << times_s[i];
        truth << "\n";
      }
    const auto ypr = YawPitchRollFromRotation(poses[i].rotation);
    poses_csv << name << "," << poses[i].translation.x() << ","
              << poses[i].translation.y() << "," << poses[i].translation.z() << ","
              << ypr.yaw_deg << "," << ypr.pitch_deg << "," << ypr.roll_deg;
    if (timed) poses_csv << "," << times_s[i];
    poses_csv << "\n";
  }
  for (const auto& [name, text] : {std::pair{"truth_pixels.csv", truth.str()},
                                   {"truth_poses.csv", poses_csv.str()}}) {
    std::ofstream file(dir / name);
    if (!(file << text).flush()) throw InputError(a.out_dir + ": cannot write " + name);
  }
  outputs.Commit();
  *context->out << "wrote " << poses.size() << " frame(s) to " << a.out_dir << "\n";
}

struct RobustnessArgs {
  RenderArgs render;
  std::string output_path = "-";
  int trials = 40;
  std::vector<double> ranges_m = {3.0, 8.0, 15.0};
};

void RunRobustness(const RobustnessArgs& a, CommandContext* context) {
  CommandOutputs outputs("robustness", context);
  outputs.Input(a.render.camera_path)
      .Input(a.render.layout_path)
      .File(a.output_path, "-o")
      .Check();
  std::string error;
  const auto camera = io::ReadCameraFile(a.render.camera_path, &error);
  if (!camera) throw InputError(error);
  const auto layout = io::ReadLayoutFile(a.render.layout_path, &error);
  if (!layout) throw InputError(error);
  NoteLayoutUnits(*layout, a.render.layout_path, context);
  groundtest::RobustnessOptions o;
  o.render = MakeRenderOptions(a.render);
  o.trials = a.trials;
  o.seed = a.render.seed;
  if (a.trials < 1 || a.trials > 100000)
    throw InputError("--trials: must be in [1, 100000]");
  o.ranges_mm.clear();
  for (double r : a.ranges_m) {
    if (!(r > 0.0 && r < 1000.0))
      throw InputError("--ranges: each range must be in (0, 1000) m");
    o.ranges_mm.push_back(r * 1000.0);
  }
  const auto rows = groundtest::RunRobustnessStudy(*camera, *layout, o, &error);
  if (rows.empty()) throw InputError(error);
  outputs.Stage(a.output_path,
                groundtest::RobustnessMarkdown(
                    rows, o, camera->name.empty() ? a.render.camera_path : camera->name,
                    layout->name.empty() ? a.render.layout_path : layout->name));
  outputs.Commit();
}

}  // namespace

void AddRenderCommand(CLI::App& app, CommandContext* context) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd =
      app.add_subcommand("render", "Render synthetic frames of the station's lights");
  cmd->add_option("--camera", args->camera_path, "Camera intrinsics (ROS or OpenCV YAML)")
      ->required();
  cmd->add_option("--layout", args->layout_path, "Landmark layout YAML")->required();
  cmd->add_option("-o,--out", args->out_dir,
                  "Output folder (new, empty, or one dockbench wrote)")
      ->required();
  cmd->add_option("--pose", args->pose, "One frame at YAW,PITCH,ROLL (deg),X,Y,Z (mm)")
      ->delimiter(',')
      ->expected(6);
  cmd->add_option("--approach", args->approach, "An approach FROM_M,TO_M,FRAMES")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--trajectory", args->trajectory,
                  "A docking approach over time FROM_M,TO_M,SPEED_M_S,FPS: sway, heave, "
                  "surge and yaw/pitch/roll oscillation down to the last metres, where "
                  "the ring leaves the frame; the truth files gain each frame's time_s "
                  "(docs/tracking.md)")
      ->delimiter(',')
      ->expected(4);
  cmd->add_option("--buffeting", args->buffeting,
                  "With --trajectory: a white acceleration ACCEL_M_S2,ANGULAR_DEG_S2 "
                  "(densities, as pose --accel-noise) on every axis, held near the "
                  "line by a slow spring and drawn from --seed: motion a "
                  "constant-velocity filter describes (render/trajectory.h)")
      ->delimiter(',')
      ->expected(2);
  cmd->add_option("--oscillation", args->oscillation,
                  "With --trajectory: its sway, heave, surge and yaw/pitch/roll "
                  "oscillation times this (0-10, default 1; 0: a straight approach, "
                  "with --buffeting the motion a constant-velocity filter describes "
                  "and nothing else)");
  AddRenderFlags(cmd, args.get());
  cmd->callback([args, context]() { RunRender(*args, context); });

  auto rargs = std::make_shared<RobustnessArgs>();
  CLI::App* rob = app.add_subcommand(
      "robustness",
      "Robustness of light detection + pose to the paper's image deformations");
  AddOverwriteFlag(rob, context);
  rob->add_option("--camera", rargs->render.camera_path,
                  "Camera intrinsics (ROS or OpenCV YAML)")
      ->required();
  rob->add_option("--layout", rargs->render.layout_path, "Landmark layout YAML")
      ->required();
  rob->add_option("-o,--output", rargs->output_path, "Markdown table ('-' for stdout)");
  rob->add_option("--trials", rargs->trials, "Frames per deformation level");
  rob->add_option("--ranges", rargs->ranges_m, "Ranges in metres, used in turn")
      ->delimiter(',');
  AddRenderFlags(rob, &rargs->render);
  rob->callback([rargs, context]() { RunRobustness(*rargs, context); });
}

}  // namespace dockbench
