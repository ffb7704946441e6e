#include "dockbench/layout/design_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "dockbench/io/file_util.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/io/report_format.h"
#include "dockbench/layout/design_json.h"

namespace dockbench::layout {
namespace {

namespace fs = std::filesystem;
std::string F(double v, int digits = 2) { return io::report_format::Fixed(v, digits); }
std::string C(double v, int digits = 4) { return io::report_format::CsvFixed(v, digits); }

// Names and colours come from files: escaped, so that no name can break
// (or add to) the drawing.
std::string Xml(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : "`, `") + s;
  return out;
}

std::string Label(const DesignCandidate& c) {
  return c.start_index < 0 ? std::string("start layout")
                           : std::to_string(c.num_lights) + " lights, start " +
                                 std::to_string(c.start_index);
}

void Row(std::ostringstream& md, const std::string& what, const DesignCandidate& c) {
  const DesignScore& s = c.score;
  md << "| " << what << " | " << c.num_lights << " | " << (s.feasible ? "yes" : "no")
     << " | " << F(s.rotation_p95_deg, 3) << " | " << F(s.position_p95_mm, 1) << " | "
     << F(s.mc_rotation_p95_deg, 3) << " | " << F(s.mc_position_p95_mm, 1) << " | "
     << F(s.symmetry_margin_sigma, 1) << " | " << s.final_covered << "/" << s.final_cells
     << " | " << F(s.dead_light_ratio, 2) << " | "
     << (s.violations.empty() ? "" : s.violations.front()) << " |\n";
}

std::string Markdown(const DesignProblem& p, const DesignResult& r) {
  const DesignSpec& s = p.spec;
  std::ostringstream md;
  md << "# Layout design" << (s.name.empty() ? "" : ": " + s.name) << "\n\n"
     << "Spec `" << p.spec_source << "`; camera"
     << (p.camera_sources.size() > 1 ? "s" : "") << " `" << Join(p.camera_sources) << "`"
     << (p.camera_sources.size() > 1 ? " (the worst counts)" : "") << ", envelope `"
     << p.envelope_source << "` (" << p.envelope.NumCells() << " cells, pixel sigma "
     << F(p.envelope.pixel_sigma_px) << " px). " << s.min_lights << " to " << s.max_lights
     << " lights at radius " << F(s.min_radius_mm, 1) << " to " << F(s.max_radius_mm, 1)
     << " mm, height up to " << F(s.max_height_mm, 1) << " mm, " << s.keep_out.size()
     << " keep-out zone(s), spacing >= " << F(s.min_spacing_mm, 1) << " mm"
     << (s.colour_is_cue ? ", colours a cue" : "") << ".\n\nObjective `"
     << DesignObjectiveName(s.objective)
     << "`: the 95th percentile over the cruise cells (where the placement's outer "
        "circle fits the image) of each cell's RMS error: bound = Cramer-Rao at the "
        "nominal pose from the lights detected there, MC = layout check's Monte "
        "Carlo of the full solver. Constraints: symmetry margin >= "
     << F(s.min_symmetry_margin_sigma, 1)
     << " sigma (the nearest relabeling's worst light at the farthest distance), "
        "final-approach coverage (cells with >= 4 lights detected) >= "
     << F(s.min_final_approach_coverage, 2) << ", one light dead "
     << (s.max_dead_light_ratio > 0 ? "at most x" + F(s.max_dead_light_ratio, 2)
                                    : std::string("not constrained"))
     << ".\n\nSearch: seed " << s.seed << ", " << r.starts << " starts (" << s.starts
     << " per light count), " << s.iterations << " Ceres iterations each, "
     << r.evaluations << " bound evaluations; " << s.finalists
     << " finalists re-scored by the Monte Carlo ("
     << (s.finalist_trials > 0 ? s.finalist_trials : p.envelope.trials_per_cell)
     << " trials per cell).\n\n";
  const char* head =
      "| candidate | lights | feasible | rot p95 bound (deg) | pos p95 bound (mm) | "
      "rot p95 MC (deg) | pos p95 MC (mm) | symmetry margin (sigma) | final approach "
      "covered | one dead x | first violation |\n|---|---|---|---|---|---|---|---|---|"
      "---|---|\n";
  if (r.best()) {
    md << "## Best against the start\n\n" << head;
    if (r.start) Row(md, "start: " + r.start->layout.name, *r.start);
    Row(md, "best: " + Label(*r.best()), *r.best());
    md << "\nThe best layout is `best.yaml`; `drawing.svg` shows it beside the start; "
          "`check/` is layout check's full report.\n\n";
  }
  md << "## Best per number of lights\n\n" << head;
  for (const auto& c : r.best_per_count) Row(md, Label(c), c);
  md << "\n## Ranked candidates (first 20 of " << r.ranked.size() << ")\n\n" << head;
  for (std::size_t i = 0; i < r.ranked.size() && i < 20; ++i)
    Row(md, std::to_string(i + 1) + ". " + Label(r.ranked[i]), r.ranked[i]);
  return md.str();
}

std::string Csv(const DesignResult& r) {
  std::ostringstream csv;
  csv << "rank,num_lights,start_index,placed,feasible,rotation_p95_deg,position_p95_mm,"
         "mc_rotation_p95_deg,mc_position_p95_mm,symmetry_margin_mm,"
         "symmetry_margin_sigma,final_cells,final_covered,dead_light_ratio,"
         "dead_light_id,placement_violation_mm,evaluations\n";
  for (std::size_t i = 0; i < r.ranked.size(); ++i) {
    const DesignCandidate& c = r.ranked[i];
    const DesignScore& s = c.score;
    csv << i + 1 << "," << c.num_lights << "," << c.start_index << "," << c.placed << ","
        << s.feasible << "," << C(s.rotation_p95_deg) << "," << C(s.position_p95_mm)
        << "," << C(s.mc_rotation_p95_deg) << "," << C(s.mc_position_p95_mm) << ","
        << C(s.symmetry_margin_mm) << "," << C(s.symmetry_margin_sigma) << ","
        << s.final_cells << "," << s.final_covered << "," << C(s.dead_light_ratio) << ","
        << s.dead_light_id << "," << C(s.placement_violation_mm) << "," << c.evaluations
        << "\n";
  }
  return csv.str();
}

}  // namespace

std::vector<std::vector<LayoutReportInput>> DesignChecks(const DesignProblem& problem,
                                                         const DesignResult& result,
                                                         int threads) {
  std::vector<std::vector<LayoutReportInput>> checks;
  LayoutCheckOptions options;
  options.threads = threads;
  for (const auto& camera : problem.cameras) {
    auto& c = checks.emplace_back();
    if (problem.start)
      c.push_back({problem.start_source,
                   RunLayoutCheck(*problem.start, camera, problem.envelope, options)});
    if (result.best())
      c.push_back({"best.yaml", RunLayoutCheck(result.best()->layout, camera,
                                               problem.envelope, options)});
  }
  return checks;
}

std::string CheckFolderName(int camera) {
  return camera == 0 ? "check" : "check-camera" + std::to_string(camera + 1);
}

std::string DesignDrawingSvg(const DesignProblem& problem,
                             const std::vector<const Layout*>& layouts) {
  const DesignSpec& s = problem.spec;
  double extent = s.max_radius_mm;
  for (const Layout* l : layouts)
    for (const auto& m : l->landmarks)
      extent = std::max(extent, m.position_in_station_mm.head<2>().norm());
  extent *= 1.15;
  const double panel = 400.0, scale = 0.5 * panel / extent;
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << panel * layouts.size()
      << "\" height=\"" << panel + 30
      << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (std::size_t k = 0; k < layouts.size(); ++k) {
    const double cx = panel * (k + 0.5), cy = 30 + 0.5 * panel;
    // Seen from the approaching camera: station x right, y down.
    auto X = [&](double x) { return cx + scale * x; };
    auto Y = [&](double y) { return cy + scale * y; };
    svg << "<text x=\"" << cx << "\" y=\"18\" text-anchor=\"middle\">" << layouts[k]->name
        << " (" << layouts[k]->landmarks.size() << " lights)</text>\n";
    std::vector<double> circles = {s.max_radius_mm};
    if (s.min_radius_mm < s.max_radius_mm) circles.push_back(s.min_radius_mm);
    for (double r : circles) {
      svg << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"" << scale * r
          << "\" fill=\"none\" stroke=\"#999\" stroke-dasharray=\"4 3\"/>\n";
    }
    for (const auto& z : s.keep_out)
      svg << "<circle cx=\"" << X(z.centre_mm.x()) << "\" cy=\"" << Y(z.centre_mm.y())
          << "\" r=\"" << scale * z.radius_mm
          << "\" fill=\"#f4cccc\" fill-opacity=\"0.6\" stroke=\"#c00\"/>\n";
    for (const auto& m : layouts[k]->landmarks) {
      const auto& p = m.position_in_station_mm;
      const std::string fill = m.colour.empty() ? "#1f4fd1" : Xml(m.colour);
      svg << "<circle cx=\"" << X(p.x()) << "\" cy=\"" << Y(p.y()) << "\" r=\"7\" fill=\""
          << fill << "\" stroke=\"black\"/>\n<text x=\"" << X(p.x()) + 9 << "\" y=\""
          << Y(p.y()) - 9 << "\">" << m.id
          << (p.z() < 0 ? " (+" + F(-p.z(), 0) + " mm)" : "") << "</text>\n";
    }
  }
  svg << "</svg>\n";
  return svg.str();
}

bool FillDesignReport(const DesignProblem& problem, const DesignResult& result,
                      const std::vector<std::vector<LayoutReportInput>>& checks,
                      const std::string& dir, bool plots, std::vector<std::string>* notes,
                      std::string* error) {
  const fs::path out(dir);
  std::vector<std::pair<std::string, std::string>> files = {
      {"report.md", Markdown(problem, result)},
      {"candidates.csv", Csv(result)},
      {"design.json", DesignResultJson(problem, result)}};
  std::vector<const Layout*> drawn;
  if (result.start) drawn.push_back(&result.start->layout);
  if (result.best()) {
    files.push_back({"best.yaml", io::LayoutToYaml(result.best()->layout)});
    drawn.push_back(&result.best()->layout);
  }
  if (!drawn.empty()) files.push_back({"drawing.svg", DesignDrawingSvg(problem, drawn)});
  for (const auto& [name, text] : files)
    if (!io::WriteFileAtomically((out / name).string(), text, error)) return false;
  for (std::size_t k = 0; k < checks.size(); ++k) {
    const fs::path dir_k = out / CheckFolderName(static_cast<int>(k));
    std::error_code ec;
    fs::create_directory(dir_k, ec);
    if (ec) {
      *error = dir_k.string() + ": " + ec.message();
      return false;
    }
    if (!FillLayoutReport(checks[k], problem.envelope, problem.camera_sources[k],
                          problem.envelope_source, dir_k.string(), plots, notes, error))
      return false;
  }
  return true;
}

}  // namespace dockbench::layout
