// `dockbench layout check|compare|ring`: numbers for a landmark layout before
// the station is built.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <ostream>
#include <sstream>

#include "commands.h"
#include "dockbench/calib/detect.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/io/image_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/io/report_format.h"
#include "dockbench/layout/check.h"
#include "dockbench/layout/design.h"
#include "dockbench/layout/design_report.h"
#include "dockbench/layout/envelope.h"
#include "dockbench/layout/report.h"
#include "dockbench/lights/frame.h"
#include "dockbench/pose/layout.h"
#include "dockbench/workflow/layout_fit.h"
#include "dockbench/workflow/pose_frames.h"
#include "dockbench/workflow/study_request.h"
#include "option_flags.h"
#include "outputs.h"

namespace dockbench {
namespace {

struct LayoutArgs {
  std::vector<std::string> layout_paths;
  std::string camera_path, envelope_path, output_dir;
  workflow::LayoutCheckOverrides overrides;  // --trials, --seed, --threads
  bool no_plots = false, quiet = false;
};

struct DesignArgs {
  std::string spec_path, output_dir;
  int threads = 0;
  bool no_plots = false, quiet = false;
};

void RunDesign(const DesignArgs& a, CommandContext* context) {
  const std::string out_dir =
      !a.output_dir.empty()
          ? a.output_dir
          : "layout-design-" + std::filesystem::path(a.spec_path).stem().string();
  std::string error;
  const auto problem = layout::ReadDesignProblem(a.spec_path, &error);
  if (!problem) throw InputError(error);
  CommandOutputs outputs("layout design", context);
  outputs.Input(a.spec_path).Input(problem->envelope_source);
  for (const auto& c : problem->camera_sources) outputs.Input(c);
  if (!problem->start_source.empty()) outputs.Input(problem->start_source);
  outputs.Folder(out_dir, "-o").Check();
  const layout::DesignSpec& s = problem->spec;
  *context->err << "layout design: " << s.min_lights << " to " << s.max_lights
                << " lights x " << s.starts << " starts, " << s.iterations
                << " iterations each, " << s.finalists << " finalists, "
                << problem->envelope.NumCells() << " cells, seed " << s.seed << "\n";
  layout::DesignOptions options;
  options.threads = a.threads;
  if (!a.quiet && ::isatty(STDERR_FILENO))
    options.progress = [context](const std::string& stage, int done, int total) {
      *context->err << "\rlayout design: " << stage << " " << done << "/" << total
                    << (done == total ? "\n" : "") << std::flush;
    };
  const auto t0 = std::chrono::steady_clock::now();
  const layout::DesignResult result = layout::RunLayoutDesign(*problem, options);
  const layout::DesignCandidate* best = result.best();
  if (!best || !best->placed) throw RunError("layout design: no start could be placed");
  const auto checks = layout::DesignChecks(*problem, result, a.threads);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<std::string> notes;
  if (!layout::FillDesignReport(*problem, result, checks, outputs.StagingFolder(out_dir),
                                !a.no_plots, &notes, &error))
    throw RunError(error);
  outputs.Commit();
  for (const auto& n : notes) *context->err << "layout design: note: " << n << "\n";
  const layout::DesignScore& b = best->score;
  *context->out << "layout design: report in " << out_dir
                << "/ (report.md, best.yaml, drawing.svg, candidates.csv, design.json, "
                   "check/); "
                << seconds << " s\n  best: " << best->num_lights << " lights, "
                << (b.feasible ? "meets every constraint" : "misses: " + b.violations[0])
                << "; " << layout::DesignObjectiveName(s.objective) << " "
                << io::report_format::Fixed(b.mc_objective, 3) << " (Monte Carlo), "
                << io::report_format::Fixed(b.objective, 3)
                << " (bound); symmetry margin "
                << io::report_format::Fixed(b.symmetry_margin_sigma, 1) << " sigma\n";
  if (result.start)
    *context->out << "  start " << result.start->layout.name << ": "
                  << layout::DesignObjectiveName(s.objective) << " "
                  << io::report_format::Fixed(result.start->score.mc_objective, 3)
                  << " (Monte Carlo), "
                  << io::report_format::Fixed(result.start->score.objective, 3)
                  << " (bound); symmetry margin "
                  << io::report_format::Fixed(result.start->score.symmetry_margin_sigma,
                                              1)
                  << " sigma\n";
}

struct RingArgs {
  int n = 8;
  double radius_mm = 600.0, start_deg = 0.0;
  std::string name, output = "-";
};

void RunCheck(const LayoutArgs& a, CommandContext* context, bool compare) {
  if (a.layout_paths.empty()) throw InputError("give at least one layout");
  const std::string out_dir =
      !a.output_dir.empty()
          ? a.output_dir
          : (compare ? std::string("layout-compare")
                     : "layout-check-" +
                           std::filesystem::path(a.layout_paths[0]).stem().string());
  CommandOutputs outputs(compare ? "layout compare" : "layout check", context);
  outputs.Input(a.camera_path).Input(a.envelope_path);
  for (const auto& p : a.layout_paths) outputs.Input(p);
  outputs.Folder(out_dir, "-o").Check();
  std::string error;
  const auto camera = io::ReadCameraFile(a.camera_path, &error);
  if (!camera) throw InputError(error);
  auto envelope = layout::ReadEnvelopeFile(a.envelope_path, &error);
  if (!envelope) throw InputError(error);
  if (!a.overrides.ApplyTo(&*envelope, false, &error)) throw InputError(error);
  if (compare && a.layout_paths.size() < 2)
    throw InputError("layout compare: give at least two layouts");
  std::vector<Layout> layouts;
  for (const auto& p : a.layout_paths) {
    auto l = io::ReadLayoutFile(p, &error);
    if (!l) throw InputError(error);
    NoteLayoutUnits(*l, p, context);
    if (l->name.empty()) l->name = std::filesystem::path(p).stem().string();
    layouts.push_back(*l);
  }
  *context->err << "layout: " << layouts.size() << " layout(s) x " << envelope->NumCells()
                << " cells x " << envelope->trials_per_cell << " trials, seed "
                << envelope->seed << "\n";
  std::vector<layout::LayoutReportInput> inputs;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < layouts.size(); ++i) {
    layout::LayoutCheckOptions options;
    options.threads = a.overrides.threads;
    const std::string label = layouts[i].name;
    if (!a.quiet && ::isatty(STDERR_FILENO))
      options.progress = [context, label](int done, int total) {
        *context->err << "\rlayout " << label << ": " << done << "/" << total << " cells"
                      << (done == total ? "\n" : "") << std::flush;
      };
    inputs.push_back({a.layout_paths[i],
                      layout::RunLayoutCheck(layouts[i], *camera, *envelope, options)});
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<std::string> notes;
  if (!layout::FillLayoutReport(inputs, *envelope, a.camera_path, a.envelope_path,
                                outputs.StagingFolder(out_dir), !a.no_plots, &notes,
                                &error)) {
    throw RunError(error);
  }
  outputs.Commit();
  for (const auto& n : notes) *context->err << "layout: note: " << n << "\n";
  *context->out << "layout: report in " << out_dir
                << "/ (report.md, report.json, cells.csv"
                << (!a.no_plots && notes.empty() ? ", plots/" : "") << "); " << seconds
                << " s\n";
  for (const auto& in : inputs)
    *context->out << "  " << in.result.layout_name << ": "
                  << (envelope->requirements.empty() ? "no requirements"
                      : in.result.pass               ? "PASS"
                                                     : "FAIL")
                  << (in.result.failures.empty()
                          ? ""
                          : " (" + std::to_string(in.result.failures.size()) +
                                " failing cells)")
                  << "; " << in.result.symmetry.explanation << "\n";
  // A failed verdict is the check's answer, not an error: exit 3, so that a
  // build script can gate on it (compare reports and exits 0).
  if (!compare && !envelope->requirements.empty())
    for (const auto& in : inputs)
      if (!in.result.pass) context->exit_code = kExitRequirementsFailed;
}

struct FitArgs {
  std::string camera_path, layout_path, images, output, report = "-";
  // The pose command's options that fit has (kFitFrameOptions).
  workflow::PoseOptions frame_options;
  std::vector<double> scale_distance;  // id, id, mm
  // The fit's own options, bound to the flags so their defaults are the
  // library's.
  calib::LayoutFitOptions fit;
  std::string camera_output;
};

void RunFit(const FitArgs& a, CommandContext* context) {
  CommandOutputs outputs("layout fit", context);
  outputs.Input(a.camera_path).Input(a.layout_path).Images(a.images);
  outputs.File(a.output, "-o").File(a.report, "--report");
  if (!a.camera_output.empty()) outputs.File(a.camera_output, "--camera-output");
  outputs.Check();
  std::string error;
  const auto camera = io::ReadCameraFile(a.camera_path, &error);
  if (!camera) throw InputError(error);
  const auto layout = io::ReadLayoutFile(a.layout_path, &error);
  if (!layout) throw InputError(error);
  NoteLayoutUnits(*layout, a.layout_path, context);
  const std::vector<std::string> images = io::ListImages(a.images);
  if (images.empty()) throw InputError("--images: no image in '" + a.images + "'");
  if (!a.frame_options.Validate(workflow::kCameraFrames, false, &error))
    throw InputError(error);
  const std::optional<lights::FramePipelineOptions> pipeline =
      workflow::PipelineOptionsOf(*camera, *layout, a.frame_options, &error);
  if (!pipeline) throw InputError(error);
  calib::LayoutFitOptions options = a.fit;
  if (!a.camera_output.empty() && !options.free_intrinsics)
    throw InputError(
        "--camera-output: only with --free-intrinsics (the camera is not changed "
        "otherwise)");
  if (!a.scale_distance.empty()) {
    options.scale_ids[0] = static_cast<int>(a.scale_distance[0]);
    options.scale_ids[1] = static_cast<int>(a.scale_distance[1]);
    options.scale_distance_mm = a.scale_distance[2];
    if (options.scale_ids[0] != a.scale_distance[0] ||
        options.scale_ids[1] != a.scale_distance[1])
      throw InputError("--scale-distance: expected ID,ID,MM with integer ids");
    if (!(a.scale_distance[2] >= calib::kMinScaleDistanceMm &&
          a.scale_distance[2] <= calib::kMaxScaleDistanceMm)) {
      std::ostringstream why;
      why << "--scale-distance: " << a.scale_distance[2]
          << " mm: the distance between the two lights must be in [1, 100000] mm (a "
             "tape measurement, in millimetres)";
      throw InputError(why.str());
    }
  }
  if (!options.Validate(&error)) throw InputError("options: " + error);
  const workflow::LayoutFitFromImagesResult r =
      workflow::FitLayoutFromImages(*camera, *layout, images, *pipeline, options);
  if (r.fit.status == calib::LayoutFitStatus::kInvalidInput)
    throw InputError(r.fit.message);
  if (!r.fit.ok())
    RaiseOutcome(
        calib::OutcomeOf(r.fit.status),
        std::string(calib::LayoutFitStatusName(r.fit.status)) + ": " + r.fit.message);
  outputs.Stage(a.output, calib::FittedLayoutYaml(r.fit, a.layout_path));
  outputs.Stage(a.report, workflow::LayoutFitReportMarkdown(r, a.layout_path));
  if (!a.camera_output.empty())
    outputs.Stage(a.camera_output, io::CameraToRosYaml(r.fit.camera));
  outputs.Commit();
  *context->err << "layout fit: " << r.fit.frames_used.size() << " of " << r.frames
                << " frames used, RMS " << r.fit.rms_start_px << " px on the start, "
                << r.fit.rms_fitted_px << " px fitted\n";
}

}  // namespace

void AddLayoutCommand(CLI::App& app, CommandContext* context) {
  CLI::App* layout =
      app.add_subcommand("layout", "Validate landmark layouts before a station is built");
  layout->require_subcommand(1);
  for (bool compare : {false, true}) {
    auto args = std::make_shared<LayoutArgs>();
    CLI::App* cmd = layout->add_subcommand(
        compare ? "compare" : "check",
        compare ? "Several layouts side by side over one approach envelope"
                : "Accuracy, ambiguity, symmetry and detectability of a layout over an "
                  "approach envelope. Exit 0 when it meets the envelope's requirements "
                  "(or there are none), 3 when it fails one, 2 for bad input, 1 for a "
                  "failure while running");
    if (compare)
      cmd->add_option("--layouts", args->layout_paths, "Layout YAML files")->required();
    else
      cmd->add_option("--layout", args->layout_paths, "Layout YAML file")
          ->required()
          ->expected(1);
    cmd->add_option("--camera", args->camera_path,
                    "Camera intrinsics (ROS or OpenCV YAML)")
        ->required();
    cmd->add_option("--envelope", args->envelope_path,
                    "Approach envelope YAML (docs/layout.md)")
        ->required();
    cmd->add_option("-o,--output", args->output_dir, "Report folder");
    AddOptionFlags(
        cmd, workflow::LayoutCheckOverrideTable(),
        std::shared_ptr<workflow::LayoutCheckOverrides>(args, &args->overrides));
    cmd->add_flag("--no-plots", args->no_plots, "Do not run gnuplot");
    cmd->add_flag("--quiet", args->quiet, "No progress display");
    cmd->callback([args, context, compare]() { RunCheck(*args, context, compare); });
  }
  auto fit = std::make_shared<FitArgs>();
  CLI::App* fit_cmd =
      layout->add_subcommand("fit",
                             "Fit the station as built from footage: a bundle adjustment "
                             "of every light's position over many frames");
  AddOverwriteFlag(fit_cmd, context);
  fit_cmd->add_option("--camera", fit->camera_path, "Camera intrinsics of the footage")
      ->required();
  fit_cmd->add_option("--layout", fit->layout_path, "Starting layout (e.g. the drawing)")
      ->required();
  fit_cmd->add_option("--images", fit->images, "A folder or glob of frames")->required();
  fit_cmd->add_option("-o,--output", fit->output, "Fitted layout YAML")->required();
  fit_cmd->add_option("--report", fit->report, "Markdown report ('-': standard output)");
  // The light identities as pose finds them, with pose's options (--track:
  // frames in name order, one clip after another).
  AddOptionFlags(
      fit_cmd, workflow::PoseOptionTable(),
      std::shared_ptr<workflow::PoseOptions>(fit, &fit->frame_options),
      OnlyFlags({"--attitude-prior", "--layout-sigma", "--colour-key", "--track"}));
  fit_cmd
      ->add_option("--scale-distance", fit->scale_distance,
                   "Fix the scale by a measured distance between two lights: ID,ID,MM "
                   "(default: the starting "
                   "layout's RMS radius)")
      ->delimiter(',')
      ->expected(3);
  fit_cmd->add_flag("--planar", fit->fit.planar,
                    "Keep every light in the station's z = 0 plane");
  fit_cmd->add_flag(
      "--free-intrinsics", fit->fit.free_intrinsics,
      "Free fx, fy, cx, cy, k1, k2 too (self-calibration on the footage; a diagnostic)");
  fit_cmd
      ->add_option("--huber", fit->fit.huber_sigmas,
                   "Huber loss scale, in sigmas of each light's centroid")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 1e6));
  fit_cmd
      ->add_option("--sigma-floor", fit->fit.sigma_floor_px,
                   "Floor on each light's centroid sigma (px)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  fit_cmd
      ->add_option("--max-iterations", fit->fit.max_iterations,
                   "Solver iterations (each solve)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  fit_cmd->add_option("--camera-output", fit->camera_output,
                      "With --free-intrinsics: write the fitted camera");
  fit_cmd
      ->add_option("--min-lights", fit->fit.min_lights_per_frame,
                   "Use frames with at least this many identified lights")
      ->capture_default_str()
      ->check(CLI::Range(3, 1000));
  fit_cmd->callback([fit, context]() { RunFit(*fit, context); });

  auto design = std::make_shared<DesignArgs>();
  CLI::App* design_cmd = layout->add_subcommand(
      "design",
      "Search the layouts a spec allows (lights, placement, spacing, colours) for the "
      "one that poses best over its envelope and meets its constraints (symmetry "
      "margin, final-approach coverage, a dead light); docs/layout-design.md");
  design_cmd->add_option("spec", design->spec_path, "Design spec YAML")->required();
  design_cmd->add_option("-o,--output", design->output_dir, "Report folder");
  design_cmd->add_option("--threads", design->threads, "Threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  design_cmd->add_flag("--no-plots", design->no_plots, "Do not run gnuplot");
  design_cmd->add_flag("--quiet", design->quiet, "No progress display");
  design_cmd->callback([design, context]() { RunDesign(*design, context); });

  auto ring = std::make_shared<RingArgs>();
  CLI::App* cmd =
      layout->add_subcommand("ring", "Write a ring layout: n lights on a circle");
  AddOverwriteFlag(cmd, context);
  cmd->add_option("--n", ring->n, "Number of lights")->check(CLI::Range(4, 1000));
  cmd->add_option("--radius", ring->radius_mm, "Radius (mm)")->check(CLI::PositiveNumber);
  cmd->add_option("--start", ring->start_deg,
                  "Angle of light 0 from station +x towards +y (deg)");
  cmd->add_option("--name", ring->name, "Layout name");
  cmd->add_option("-o,--output", ring->output, "Output YAML ('-' for stdout)");
  cmd->callback([ring, context]() {
    if (!(ring->radius_mm >= 1.0 && ring->radius_mm <= 1e6))
      throw InputError("--radius: must be in [1, 1e6] mm");
    if (!(std::abs(ring->start_deg) <= 1e6))
      throw InputError("--start: must be within 1e6 deg");
    CommandOutputs outputs("layout ring", context);
    outputs.File(ring->output, "-o").Check();
    Layout l = MakeRingLayout(ring->n, ring->radius_mm, ring->start_deg);
    if (!ring->name.empty()) l.name = ring->name;
    outputs.Stage(ring->output, io::LayoutToYaml(l));
    outputs.Commit();
  });
}

}  // namespace dockbench
