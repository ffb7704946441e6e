#include "dockbench/groundtest/report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "dockbench/io/file_util.h"
#include "dockbench/io/json_text.h"
#include "dockbench/io/report_format.h"
#include "dockbench/pose/euler.h"

namespace dockbench::groundtest {
namespace {

namespace fs = std::filesystem;
const char* kAxes[6] = {"yaw", "pitch", "roll", "x", "y", "z"};

std::string F(double v, int digits = 3) { return io::report_format::Fixed(v, digits); }
std::string C(double v, int digits) { return io::report_format::CsvFixed(v, digits); }

std::string Sigma(double s) { return F(s, 2); }

nlohmann::json Num(double v) { return io::report_format::Number(v); }

nlohmann::json DistJson(const Distribution& d) {
  return {{"count", d.count},
          {"mean", Num(d.mean)},
          {"median", Num(d.median)},
          {"p95", Num(d.p95)},
          {"max", Num(d.max)}};
}

nlohmann::json Vec6Json(const Vector6d& v) {
  nlohmann::json j;
  for (int a = 0; a < 6; ++a) j[kAxes[a]] = Num(v[a]);
  return j;
}

void Markdown(std::ostream& md, const Study& study, const GroundStudyResult& result,
              bool have_plots) {
  const auto& s = study.settings;
  md << "# Ground study: " << study.path << "\n\n"
     << "dockbench 0.1.0; solver `" << StudySolverName(s.solver)
     << (s.opencv_refine_lm ? " + RefineLM" : "") << "`; " << s.trials
     << " trials per noise level; seed " << s.seed
     << " (trial k of case c at level l draws from SplitMix64(seed, l, c, k)).\n"
     << "Camera `" << study.camera_path << "` (" << study.camera.width_px << " x "
     << study.camera.height_px << ", fx " << F(study.camera.fx_px, 2) << " px, "
     << "distortion " << DistortionModelName(study.camera.distortion_model)
     << "); layout `" << study.layout_path << "` (" << study.layout.landmarks.size()
     << " lights).\n"
     << "Angles in degrees (yaw, pitch, roll as in docs/frames.md), positions of the "
        "station "
        "origin in the camera frame in mm.\n\n";

  md << "## Mean estimates, as the paper tabulates them\n\n"
     << "| case | sigma (px) | yaw | pitch | roll | x | y | z "
        "|\n|---|---|---|---|---|---|---|---|\n";
  for (std::size_t c = 0; c < study.cases.size(); ++c) {
    const Vector6d& t = result.levels[0].cases[c].truth;
    md << "| " << study.cases[c].id << " | truth | " << F(t[0], 1) << " | " << F(t[1], 1)
       << " | " << F(t[2], 1) << " | " << F(t[3], 1) << " | " << F(t[4], 1) << " | "
       << F(t[5], 1) << " |\n";
    for (const auto& L : result.levels) {
      const Vector6d& m = L.cases[c].mean_estimate;
      md << "| " << study.cases[c].id << " | " << Sigma(L.sigma_px) << " | " << F(m[0])
         << " | " << F(m[1]) << " | " << F(m[2]) << " | " << F(m[3]) << " | " << F(m[4])
         << " | " << F(m[5]) << " |\n";
    }
  }
  md << "\n## The paper's metric\n\nMean estimate over the trials first, then |mean - "
        "truth| per "
        "axis, averaged over cases and axes. It hides the trial-to-trial spread; the "
        "next "
        "sections do not.\n\n"
     << "| sigma (px) | orientation (deg) | position (mm) | orientation with the "
        "boresight removed "
        "(deg) |\n|---|---|---|---|\n";
  for (const auto& L : result.levels)
    md << "| " << Sigma(L.sigma_px) << " | " << F(L.paper.orientation_deg) << " | "
       << F(L.paper.position_mm) << " | " << F(L.paper_without_boresight.orientation_deg)
       << " |\n";

  md << "\n## Per-trial statistics\n\nGeodesic rotation error (deg), position error norm "
        "(mm) and "
        "its share of the range (%), over the trials of each case, and the 95th "
        "percentile of the "
        "absolute error per axis; failures are trials without a pose, ambiguous ones "
        "have a second candidate within a cost factor of "
     << F(s.ambiguity_cost_ratio, 2) << ".\n";
  for (const auto& L : result.levels) {
    md << "\n### sigma = " << Sigma(L.sigma_px) << " px\n\n"
       << "| case | failures | ambiguous | rot median | rot p95 | pos median | pos p95 | "
          "pos "
          "median % | yaw p95 | pitch p95 | roll p95 | x p95 | y p95 | z p95 |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : L.cases) {
      md << "| " << r.case_id << " | " << r.failures << " | " << r.ambiguous << " | "
         << F(r.rotation_error_deg.median) << " | " << F(r.rotation_error_deg.p95)
         << " | " << F(r.position_error_mm.median, 2) << " | "
         << F(r.position_error_mm.p95, 2) << " | "
         << F(r.relative_position_error_percent.median) << " |";
      for (int a = 0; a < 6; ++a)
        md << " " << F(r.abs_axis_error[a].p95, a < 3 ? 3 : 2) << " |";
      md << "\n";
    }
    md << "| all | " << L.failures << " | " << L.ambiguous << " | "
       << F(L.rotation_error_deg.median) << " | " << F(L.rotation_error_deg.p95) << " | "
       << F(L.position_error_mm.median, 2) << " | " << F(L.position_error_mm.p95, 2)
       << " | | | | | | | |\n";
  }

  md << "\n## Predicted against observed spread\n\nPredicted: the mean over trials of "
        "the 1-sigma "
        "that `dockbench pose` reports (covariance scaled by the level's sigma). "
        "Observed: the "
        "standard deviation of the estimates over the trials. A ratio near 1 means the "
        "reported "
        "uncertainty can be trusted.\n\n"
     << "| case | sigma (px) | yaw | pitch | roll | x | y | z "
        "|\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& L : result.levels) {
    if (L.sigma_px <= 0.0) continue;
    for (const auto& r : L.cases) {
      md << "| " << r.case_id << " | " << Sigma(L.sigma_px) << " |";
      for (int a = 0; a < 6; ++a) {
        if (r.has_predicted_sigma)
          md << " " << F(r.predicted_sigma_mean[a], a < 3 ? 3 : 2) << " / "
             << F(r.observed_std[a], a < 3 ? 3 : 2) << " |";
        else
          md << " - / " << F(r.observed_std[a], a < 3 ? 3 : 2) << " |";
      }
      md << "\n";
    }
  }

  md << "\n## Boresight (compass-to-camera misalignment)\n\nThe constant rotation B with "
        "R_estimate ~ B R_truth over all cases (chordal mean), as angle-axis about the "
        "camera "
        "axes, with its standard error from the spread of the cases. A B well above its "
        "standard error points at a mounting error of the compass, not at the solver.\n\n"
     << "| sigma (px) | about x (deg) | about y (deg) | about z (deg) | angle (deg) |\n"
        "|---|---|---|---|---|\n";
  for (const auto& L : result.levels) {
    const auto& b = L.boresight;
    md << "| " << Sigma(L.sigma_px) << " |";
    for (int a = 0; a < 3; ++a)
      md << " " << F(b.angle_axis_deg[a]) << " +- " << F(b.standard_error_deg[a]) << " |";
    md << " " << F(b.angle_deg) << " |\n";
  }
  if (have_plots)
    md << "\n## Plots\n\n![rotation error against sigma](plots/error_vs_sigma.png)\n\n"
          "![histograms of the rotation error](plots/rotation_histogram.png)\n\n"
          "SVG versions sit next to the PNGs in plots/.\n";
}

void Latex(std::ostream& tex, const Study& study, const GroundStudyResult& result) {
  tex << "% dockbench ground study: " << study.path << ", seed " << study.settings.seed
      << "\n"
      << "\\begin{tabular}{ll" << std::string(result.levels.size(), 'r') << "}\n\\hline\n"
      << "case & truth";
  for (const auto& L : result.levels) tex << " & $\\sigma = " << Sigma(L.sigma_px) << "$";
  tex << " \\\\\n\\hline\n";
  for (std::size_t c = 0; c < study.cases.size(); ++c) {
    const Vector6d& t = result.levels[0].cases[c].truth;
    for (int a = 0; a < 6; ++a) {
      tex << (a == 0 ? "(" + study.cases[c].id + ")" : std::string()) << " & " << kAxes[a]
          << ": " << F(t[a], 1);
      for (const auto& L : result.levels) tex << " & " << F(L.cases[c].mean_estimate[a]);
      tex << " \\\\\n";
    }
    tex << "\\hline\n";
  }
  tex << "\\end{tabular}\n";
}

void SummaryCsv(std::ostream& csv, const GroundStudyResult& result) {
  csv << "sigma_px,case,trials,failures,ambiguous";
  for (const char* a : kAxes) csv << ",mean_" << a;
  for (const char* a : kAxes) csv << ",abs_mean_error_" << a;
  for (const char* a : kAxes) csv << ",observed_std_" << a;
  for (const char* a : kAxes) csv << ",predicted_sigma_" << a;
  csv << ",rot_err_median_deg,rot_err_p95_deg,pos_err_median_mm,pos_err_p95_mm\n";
  for (const auto& L : result.levels)
    for (const auto& r : L.cases) {
      csv << Sigma(L.sigma_px) << "," << r.case_id << "," << r.trials << "," << r.failures
          << "," << r.ambiguous;
      for (int a = 0; a < 6; ++a) csv << "," << C(r.mean_estimate[a], 6);
      for (int a = 0; a < 6; ++a) csv << "," << C(r.paper_abs_error[a], 6);
      for (int a = 0; a < 6; ++a) csv << "," << C(r.observed_std[a], 6);
      for (int a = 0; a < 6; ++a)
        csv << "," << (r.has_predicted_sigma ? C(r.predicted_sigma_mean[a], 6) : "");
      csv << "," << C(r.rotation_error_deg.median, 6) << ","
          << C(r.rotation_error_deg.p95, 6) << "," << C(r.position_error_mm.median, 6)
          << "," << C(r.position_error_mm.p95, 6) << "\n";
    }
}

void TrialsCsvHeader(std::ostream& csv) {
  csv << "sigma_px,case,trial,status,yaw_deg,pitch_deg,roll_deg,x_mm,y_mm,z_mm,"
         "err_yaw_deg,err_pitch_deg,err_roll_deg,err_x_mm,err_y_mm,err_z_mm,"
         "rot_err_deg,pos_err_mm,ambiguous\n";
}

void TrialsCsvRows(std::ostream& csv, const Study& study, int level, int c,
                   const std::vector<TrialOutcome>& trials) {
  for (std::size_t k = 0; k < trials.size(); ++k) {
    const TrialOutcome& t = trials[k];
    csv << Sigma(study.settings.noise_levels_px[level]) << "," << study.cases[c].id << ","
        << k << "," << PoseStatusName(t.status);
    for (int a = 0; a < 6; ++a) csv << "," << (t.ok ? C(t.estimate[a], 6) : "");
    for (int a = 0; a < 6; ++a) csv << "," << (t.ok ? C(t.error[a], 6) : "");
    csv << "," << (t.ok ? C(t.rotation_error_deg, 6) : "") << ","
        << (t.ok ? C(t.position_error_mm, 6) : "") << "," << (t.ambiguous ? 1 : 0)
        << "\n";
  }
}

nlohmann::json CaseJson(const CaseLevelResult& r) {
  nlohmann::json cj;
  cj["id"] = r.case_id;
  cj["truth"] = Vec6Json(r.truth);
  cj["mean_estimate"] = Vec6Json(r.mean_estimate);
  cj["abs_mean_error"] = Vec6Json(r.paper_abs_error);
  cj["observed_std"] = Vec6Json(r.observed_std);
  if (r.has_predicted_sigma) cj["predicted_sigma"] = Vec6Json(r.predicted_sigma_mean);
  cj["trials"] = r.trials;
  cj["failures"] = r.failures;
  cj["ambiguous"] = r.ambiguous;
  cj["rotation_error_deg"] = DistJson(r.rotation_error_deg);
  cj["position_error_mm"] = DistJson(r.position_error_mm);
  cj["relative_position_error_percent"] = DistJson(r.relative_position_error_percent);
  nlohmann::json axes;
  for (int a = 0; a < 6; ++a) axes[kAxes[a]] = DistJson(r.abs_axis_error[a]);
  cj["abs_axis_error"] = axes;
  return cj;
}

// `value` as dump(2) prints it, nested `depth` levels deep.
void Indented(std::ostream& out, const nlohmann::json& value, int depth) {
  const std::string text = io::JsonText(value, 2);
  const std::string pad(2 * depth, ' ');
  for (char ch : text) {
    out << ch;
    if (ch == '\n') out << pad;
  }
}

// An object as dump(2) prints it (keys sorted), except that the member
// `streamed` is written by `write_member`: the per-case objects go to the
// file one by one instead of into one document of the whole study.
void StreamObject(std::ostream& out, const nlohmann::json& object, int depth,
                  const std::string& streamed,
                  const std::function<void(int depth)>& write_member) {
  const std::string pad(2 * (depth + 1), ' ');
  out << "{\n";
  bool first = true;
  for (const auto& [key, value] : object.items()) {
    out << (first ? "" : ",\n") << pad << io::JsonText(nlohmann::json(key)) << ": ";
    first = false;
    if (key == streamed)
      write_member(depth + 1);
    else
      Indented(out, value, depth + 1);
  }
  out << "\n" << std::string(2 * depth, ' ') << "}";
}

void SummaryJson(std::ostream& out, const Study& study, const GroundStudyResult& result) {
  nlohmann::json j;
  j["study"] = study.path;
  j["camera"] = study.camera_path;
  j["layout"] = study.layout_path;
  j["solver"] = StudySolverName(study.settings.solver);
  j["opencv_refine_lm"] = study.settings.opencv_refine_lm;
  j["trials_per_level"] = study.settings.trials;
  j["seed"] = study.settings.seed;
  j["levels"] = nullptr;  // streamed
  StreamObject(out, j, 0, "levels", [&](int depth) {
    if (result.levels.empty()) {
      out << "[]";
      return;
    }
    const std::string pad(2 * (depth + 1), ' ');
    out << "[\n";
    for (std::size_t l = 0; l < result.levels.size(); ++l) {
      const LevelResult& L = result.levels[l];
      nlohmann::json lj;
      lj["sigma_px"] = L.sigma_px;
      lj["paper_metric"] = {{"orientation_deg", Num(L.paper.orientation_deg)},
                            {"position_mm", Num(L.paper.position_mm)},
                            {"orientation_without_boresight_deg",
                             Num(L.paper_without_boresight.orientation_deg)}};
      lj["rotation_error_deg"] = DistJson(L.rotation_error_deg);
      lj["position_error_mm"] = DistJson(L.position_error_mm);
      lj["failures"] = L.failures;
      lj["ambiguous"] = L.ambiguous;
      lj["boresight"] = {
          {"valid", L.boresight.valid},
          {"angle_axis_deg",
           {Num(L.boresight.angle_axis_deg[0]), Num(L.boresight.angle_axis_deg[1]),
            Num(L.boresight.angle_axis_deg[2])}},
          {"standard_error_deg",
           {Num(L.boresight.standard_error_deg[0]),
            Num(L.boresight.standard_error_deg[1]),
            Num(L.boresight.standard_error_deg[2])}},
          {"angle_deg", Num(L.boresight.angle_deg)}};
      lj["cases"] = nullptr;  // streamed
      out << (l ? ",\n" : "") << pad;
      StreamObject(out, lj, depth + 1, "cases", [&](int case_depth) {
        if (L.cases.empty()) {
          out << "[]";
          return;
        }
        out << "[\n";
        for (std::size_t c = 0; c < L.cases.size(); ++c) {
          out << (c ? ",\n" : "") << std::string(2 * (case_depth + 1), ' ');
          Indented(out, CaseJson(L.cases[c]), case_depth + 1);
        }
        out << "\n" << std::string(2 * case_depth, ' ') << "]";
      });
    }
    out << "\n" << std::string(2 * depth, ' ') << "]";
  });
  out << "\n";
}

bool WriteText(const fs::path& path, const std::string& text, std::string* error) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) {
    if (error) *error = path.string() + ": write failed";
    return false;
  }
  return true;
}

// A report file written straight to disk by `write`, so no file of a large
// study is held in memory as a whole.
bool WriteStream(const fs::path& path, const std::function<void(std::ostream&)>& write,
                 std::string* error) {
  std::ofstream out(path, std::ios::binary);
  write(out);
  out.close();
  if (!out) {
    if (error) *error = path.string() + ": write failed (disk full?)";
    return false;
  }
  return true;
}

bool WritePlots(const Study& study, const GroundStudyResult& result, const fs::path& dir,
                const ReportOptions& options, std::string* error) {
  fs::create_directories(dir / "plots");
  std::ostringstream by_sigma;
  for (std::size_t c = 0; c < study.cases.size(); ++c) {
    by_sigma << "# case " << study.cases[c].id
             << ": sigma_px rot_median_deg rot_p95_deg pos_median_mm\n";
    for (const auto& L : result.levels)
      by_sigma << Sigma(L.sigma_px) << " " << F(L.cases[c].rotation_error_deg.median, 6)
               << " " << F(L.cases[c].rotation_error_deg.p95, 6) << " "
               << F(L.cases[c].position_error_mm.median, 6) << "\n";
    by_sigma << "\n\n";
  }
  if (!WriteText(dir / "plots/error_vs_sigma.dat", by_sigma.str(), error)) return false;
  // Histograms of the pooled rotation error per level, 40 bins up to the largest p95.
  double top = 0.0;
  for (const auto& L : result.levels) top = std::max(top, L.rotation_error_deg.p95);
  if (!(top > 0.0)) top = 1.0;
  const int bins = 40;
  std::ostringstream hist;
  for (std::size_t l = 0; l < result.levels.size(); ++l) {
    std::vector<int> counts(bins, 0);
    for (double e : result.levels[l].pooled_rotation_error_deg)
      counts[std::min(bins - 1, static_cast<int>(e / top * bins))]++;
    hist << "# sigma " << Sigma(result.levels[l].sigma_px)
         << " px: bin_centre_deg count; the last bin counts every error >= "
         << F(top * (bins - 1) / bins, 6) << " deg (overflow)\n";
    for (int b = 0; b < bins; ++b)
      hist << F((b + 0.5) * top / bins, 6) << " " << counts[b] << "\n";
    hist << "\n\n";
  }
  if (!WriteText(dir / "plots/rotation_histogram.dat", hist.str(), error)) return false;
  std::ostringstream gp;
  for (const char* term : {"pngcairo size 900,600", "svg size 900,600"}) {
    const std::string ext = std::string(term).rfind("png", 0) == 0 ? "png" : "svg";
    gp << "set terminal " << term << "\nset output 'error_vs_sigma." << ext << "'\n"
       << "set xlabel 'pixel noise sigma (px)'\nset ylabel 'median rotation error "
          "(deg)'\n"
       << "set key outside right\nset grid\nplot ";
    // At most 20 cases drawn (a line each); the .dat file has them all.
    for (std::size_t c = 0; c < std::min<std::size_t>(study.cases.size(), 20); ++c)
      gp << (c ? ", " : "") << "'error_vs_sigma.dat' index " << c
         << " using 1:2 with linespoints title 'case " << study.cases[c].id << "'";
    gp << "\nset output 'rotation_histogram." << ext << "'\n"
       << "set xlabel 'rotation error (deg)'\nset ylabel 'trials'\nset style fill "
          "transparent solid 0.4\n"
       << "set label 1 'last bin: every error >= " << F(top * (bins - 1) / bins, 3)
       << " deg' at graph 0.98, graph 0.95 right\nplot ";
    for (std::size_t l = 0; l < result.levels.size(); ++l)
      gp << (l ? ", " : "") << "'rotation_histogram.dat' index " << l
         << " using 1:2 with boxes title 'sigma " << Sigma(result.levels[l].sigma_px)
         << " px'";
    gp << "\nunset label 1\n";
  }
  if (!WriteText(dir / "plots/plots.gp", gp.str(), error)) return false;
  return io::RunGnuplot(options.gnuplot, (dir / "plots").string(), "plots.gp", error);
}

}  // namespace

bool FillGroundStudyReport(const Study& study, const GroundStudyResult& result,
                           const std::string& dir, const ReportOptions& options,
                           std::vector<std::string>* notes, std::string* error) {
  const fs::path tmp(dir);
  if (!fs::exists(tmp / "trials.csv")) {
    if (result.trials.empty() && !study.cases.empty()) {
      if (error)
        *error =
            "trials.csv: the study was run without keeping its trials "
            "(RunGroundStudyReport streams them)";
      return false;
    }
    const bool ok = WriteStream(
        tmp / "trials.csv",
        [&](std::ostream& out) {
          TrialsCsvHeader(out);
          for (std::size_t l = 0; l < result.trials.size(); ++l)
            for (std::size_t c = 0; c < result.trials[l].size(); ++c)
              TrialsCsvRows(out, study, static_cast<int>(l), static_cast<int>(c),
                            result.trials[l][c]);
        },
        error);
    if (!ok) return false;
  }
  bool have_plots = false;
  if (options.plots) {
    if (!io::ProgramOnPath(options.gnuplot)) {
      if (notes) notes->push_back("gnuplot not found: no plots written");
    } else if (!WritePlots(study, result, tmp, options, error)) {
      return false;
    } else {
      have_plots = true;
    }
  }
  return WriteStream(
             tmp / "report.md",
             [&](std::ostream& o) { Markdown(o, study, result, have_plots); }, error) &&
         WriteStream(
             tmp / "table.tex", [&](std::ostream& o) { Latex(o, study, result); },
             error) &&
         WriteStream(
             tmp / "summary.csv", [&](std::ostream& o) { SummaryCsv(o, result); },
             error) &&
         WriteStream(
             tmp / "summary.json",
             [&](std::ostream& o) { SummaryJson(o, study, result); }, error);
}

std::optional<GroundStudyResult> RunGroundStudyReport(
    const Study& study, GroundRunOptions run, const std::string& dir,
    const ReportOptions& options, std::vector<std::string>* notes, std::string* error) {
  const fs::path path = fs::path(dir) / "trials.csv";
  std::ofstream trials(path, std::ios::binary);
  TrialsCsvHeader(trials);
  run.keep_trials = false;
  run.trials = [&](int level, int c, const std::vector<TrialOutcome>& t) {
    TrialsCsvRows(trials, study, level, c, t);
    return static_cast<bool>(trials);
  };
  GroundStudyResult result = RunGroundStudy(study, run);
  trials.close();
  if (result.stopped || !trials) {
    if (error) *error = path.string() + ": write failed (disk full?)";
    return std::nullopt;
  }
  if (!FillGroundStudyReport(study, result, dir, options, notes, error))
    return std::nullopt;
  return result;
}

bool WriteGroundStudyReport(const Study& study, const GroundStudyResult& result,
                            const std::string& out_dir, const ReportOptions& options,
                            std::vector<std::string>* notes, std::string* error) {
  return io::WriteDirectoryAtomically(
      out_dir,
      [&](const std::string& staging, std::string* why) {
        return FillGroundStudyReport(study, result, staging, options, notes, why);
      },
      error);
}

}  // namespace dockbench::groundtest
