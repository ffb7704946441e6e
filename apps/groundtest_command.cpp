// `dockbench groundtest`: the paper's noise study on a study file.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <ostream>

#include "commands.h"
#include "dockbench/groundtest/report.h"
#include "dockbench/groundtest/runner.h"
#include "dockbench/groundtest/study.h"
#include "dockbench/workflow/study_request.h"
#include "option_flags.h"
#include "outputs.h"

namespace dockbench {
namespace {

struct GroundtestArgs {
  std::string study_path, output_dir;
  workflow::GroundStudyOverrides
      overrides;  // --trials, --seed, --noise-levels, --threads
  bool no_plots = false, quiet = false;
};

void RunGroundtest(const GroundtestArgs& a, CommandContext* context) {
  std::string out_dir = a.output_dir;
  if (out_dir.empty())
    out_dir = "groundtest-" + std::filesystem::path(a.study_path).stem().string();
  CommandOutputs outputs("groundtest", context);
  outputs.Input(a.study_path).Folder(out_dir, "-o").Check();
  std::string error;
  auto study = groundtest::ReadStudyFile(a.study_path, &error);
  if (!study) throw InputError(error);
  for (const auto& why : groundtest::StudyUnitWarnings(*study))
    *context->err << "dockbench: note: " << a.study_path << ": " << why << "\n";
  outputs.Input(study->camera_path)
      .Input(study->layout_path)
      .Check();  // the files the study names
  if (!a.overrides.ApplyTo(&*study, false, &error)) throw InputError(error);

  *context->err << "groundtest: " << study->cases.size() << " cases x "
                << study->settings.noise_levels_px.size() << " noise levels x "
                << study->settings.trials << " trials, solver "
                << groundtest::StudySolverName(study->settings.solver) << ", seed "
                << study->settings.seed << "\n";
  groundtest::GroundRunOptions options;
  options.threads = a.overrides.threads;
  // A progress line only where a person watches: \r-updated lines are noise in a log.
  if (!a.quiet && ::isatty(STDERR_FILENO))
    options.progress = [context](int done, int total) {
      *context->err << "\rgroundtest: " << done << "/" << total << " (case, level) tasks"
                    << (done == total ? "\n" : "") << std::flush;
    };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> notes;
  groundtest::ReportOptions report;
  report.plots = !a.no_plots;
  const auto run = groundtest::RunGroundStudyReport(
      *study, options, outputs.StagingFolder(out_dir), report, &notes, &error);
  if (!run) throw RunError(error);
  const groundtest::GroundStudyResult& result = *run;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  outputs.Commit();
  for (const auto& n : notes) *context->err << "groundtest: note: " << n << "\n";
  *context->out << "groundtest: report in " << out_dir
                << "/ (report.md, summary.json, summary.csv, "
                << "trials.csv, table.tex"
                << (report.plots && notes.empty() ? ", plots/" : "") << "); solved in "
                << seconds << " s\n";
  for (const auto& L : result.levels)
    *context->out << "  sigma " << L.sigma_px << " px: paper metric "
                  << L.paper.orientation_deg << " deg, " << L.paper.position_mm
                  << " mm; per trial median rotation error "
                  << L.rotation_error_deg.median << " deg, position "
                  << L.position_error_mm.median << " mm; failures " << L.failures
                  << ", ambiguous " << L.ambiguous << "\n";
}

}  // namespace

void AddGroundtestCommand(CLI::App& app, CommandContext* context) {
  auto args = std::make_shared<GroundtestArgs>();
  CLI::App* cmd = app.add_subcommand(
      "groundtest",
      "The ground-experiment noise study: pixel noise x trials against ground truth");
  cmd->add_option("study", args->study_path, "Study file (YAML, docs/groundtest.md)")
      ->required();
  cmd->add_option("-o,--output", args->output_dir,
                  "Report folder (default: groundtest-<study name>)");
  AddOptionFlags(cmd, workflow::GroundStudyOverrideTable(),
                 std::shared_ptr<workflow::GroundStudyOverrides>(args, &args->overrides));
  cmd->add_flag("--no-plots", args->no_plots, "Do not run gnuplot");
  cmd->add_flag("--quiet", args->quiet, "No progress display");
  cmd->callback([args, context]() { RunGroundtest(*args, context); });
}

}  // namespace dockbench
