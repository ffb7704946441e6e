// `dockbench layout check|compare|ring`: numbers for a landmark layout before
// the station is built.
#include <chrono>
#include <filesystem>
#include <ostream>

#include <unistd.h>

#include "commands.h"
#include "outputs.h"
#include "dockbench/layout/check.h"
#include "dockbench/layout/envelope.h"
#include "dockbench/layout/report.h"
#include "dockbench/pose/camera_io.h"
#include "dockbench/pose/layout.h"

namespace dockbench {
namespace {

struct LayoutArgs {
  std::vector<std::string> layout_paths;
  std::string camera_path, envelope_path, output_dir;
  int threads = 0;
  int trials = 0;
  bool no_plots = false, quiet = false;
};

struct RingArgs {
  int n = 8;
  double radius_mm = 600.0, start_deg = 0.0;
  std::string name, output = "-";
};

void RunCheck(const LayoutArgs& a, CommandContext* context, bool compare) {
  if (a.layout_paths.empty()) throw InputError("give at least one layout");
  const std::string out_dir =
      !a.output_dir.empty() ? a.output_dir
                            : (compare ? std::string("layout-compare")
                                       : "layout-check-" + std::filesystem::path(a.layout_paths[0]).stem().string());
  CommandOutputs outputs(compare ? "layout compare" : "layout check", context);
  outputs.Input(a.camera_path).Input(a.envelope_path);
  for (const auto& p : a.layout_paths) outputs.Input(p);
  outputs.Folder(out_dir, "-o").Check();
  std::string error;
  const auto camera = ReadCameraFile(a.camera_path, &error);
  if (!camera) throw InputError(error);
  auto envelope = ReadEnvelopeFile(a.envelope_path, &error);
  if (!envelope) throw InputError(error);
  if (a.trials < 0) throw InputError("--trials: must be positive");
  if (a.threads < 0 || a.threads > 1024) throw InputError("--threads: must be in [0, 1024] (0: all cores)");
  if (a.trials > 0) envelope->trials_per_cell = a.trials;
  if (!envelope->CheckSize(&error)) throw InputError("--trials " + std::to_string(a.trials) + ": " + error);
  if (compare && a.layout_paths.size() < 2) throw InputError("layout compare: give at least two layouts");
  std::vector<Layout> layouts;
  for (const auto& p : a.layout_paths) {
    auto l = ReadLayoutFile(p, &error);
    if (!l) throw InputError(error);
    if (l->name.empty()) l->name = std::filesystem::path(p).stem().string();
    layouts.push_back(*l);
  }
  *context->err << "layout: " << layouts.size() << " layout(s) x " << envelope->NumCells() << " cells x "
                << envelope->trials_per_cell << " trials, seed " << envelope->seed << "\n";
  std::vector<LayoutReportInput> inputs;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < layouts.size(); ++i) {
    LayoutCheckOptions options;
    options.threads = a.threads;
    const std::string label = layouts[i].name;
    if (!a.quiet && ::isatty(STDERR_FILENO))
      options.progress = [context, label](int done, int total) {
        *context->err << "\rlayout " << label << ": " << done << "/" << total << " cells"
                      << (done == total ? "\n" : "") << std::flush;
      };
    inputs.push_back({a.layout_paths[i], RunLayoutCheck(layouts[i], *camera, *envelope, options)});
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<std::string> notes;
  if (!FillLayoutReport(inputs, *envelope, a.camera_path, a.envelope_path, outputs.StagingFolder(out_dir),
                        !a.no_plots, &notes, &error)) {
    throw RunError(error);
  }
  outputs.Commit();
  for (const auto& n : notes) *context->err << "layout: note: " << n << "\n";
  *context->out << "layout: report in " << out_dir << "/ (report.md, report.json, cells.csv"
                << (!a.no_plots && notes.empty() ? ", plots/" : "") << "); " << seconds << " s\n";
  for (const auto& in : inputs)
    *context->out << "  " << in.result.layout_name << ": "
                  << (envelope->requirements.empty() ? "no requirements" : in.result.pass ? "PASS" : "FAIL")
                  << (in.result.failures.empty() ? "" : " (" + std::to_string(in.result.failures.size()) + " failing cells)")
                  << "; " << in.result.symmetry.explanation << "\n";
}

}  // namespace

void AddLayoutCommand(CLI::App& app, CommandContext* context) {
  CLI::App* layout = app.add_subcommand("layout", "Validate landmark layouts before a station is built");
  layout->require_subcommand(1);
  for (bool compare : {false, true}) {
    auto args = std::make_shared<LayoutArgs>();
    CLI::App* cmd = layout->add_subcommand(
        compare ? "compare" : "check",
        compare ? "Several layouts side by side over one approach envelope"
                : "Accuracy, ambiguity, symmetry and detectability of a layout over an approach envelope");
    if (compare)
      cmd->add_option("--layouts", args->layout_paths, "Layout YAML files")->required();
    else
      cmd->add_option("--layout", args->layout_paths, "Layout YAML file")->required()->expected(1);
    cmd->add_option("--camera", args->camera_path, "Camera intrinsics (ROS or OpenCV YAML)")->required();
    cmd->add_option("--envelope", args->envelope_path, "Approach envelope YAML (docs/layout.md)")->required();
    cmd->add_option("-o,--output", args->output_dir, "Report folder");
    cmd->add_option("--threads", args->threads, "Worker threads (0: all cores)");
    cmd->add_option("--trials", args->trials, "Override the envelope's trials per cell");
    cmd->add_flag("--no-plots", args->no_plots, "Do not run gnuplot");
    cmd->add_flag("--quiet", args->quiet, "No progress display");
    cmd->callback([args, context, compare]() { RunCheck(*args, context, compare); });
  }
  auto ring = std::make_shared<RingArgs>();
  CLI::App* cmd = layout->add_subcommand("ring", "Write a ring layout: n lights on a circle");
  cmd->add_option("--n", ring->n, "Number of lights")->check(CLI::Range(4, 1000));
  cmd->add_option("--radius", ring->radius_mm, "Radius (mm)")->check(CLI::PositiveNumber);
  cmd->add_option("--start", ring->start_deg, "Angle of light 0 from station +x towards +y (deg)");
  cmd->add_option("--name", ring->name, "Layout name");
  cmd->add_option("-o,--output", ring->output, "Output YAML ('-' for stdout)");
  cmd->callback([ring, context]() {
    if (!(ring->radius_mm >= 1.0 && ring->radius_mm <= 1e6)) throw InputError("--radius: must be in [1, 1e6] mm");
    if (!(std::abs(ring->start_deg) <= 1e6)) throw InputError("--start: must be within 1e6 deg");
    CommandOutputs outputs("layout ring", context);
    outputs.File(ring->output, "-o").Check();
    Layout l = MakeRingLayout(ring->n, ring->radius_mm, ring->start_deg);
    if (!ring->name.empty()) l.name = ring->name;
    outputs.Stage(ring->output, LayoutToYaml(l));
    outputs.Commit();
  });
}

}  // namespace dockbench
