#include "dockbench/layout/report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dockbench/io/file_util.h"
#include "dockbench/io/json_text.h"
#include "dockbench/io/report_format.h"
#include "dockbench/layout/distance_summary.h"

namespace dockbench::layout {
namespace {

namespace fs = std::filesystem;

// The reports' number formats (report_format.h), two decimals by default.
std::string F(double v, int digits = 2) { return io::report_format::Fixed(v, digits); }
nlohmann::json Num(double v) { return io::report_format::Number(v); }

std::string Markdown(const std::vector<LayoutReportInput>& layouts, const Envelope& e,
                     const std::string& camera_path, const std::string& envelope_path,
                     bool plots) {
  std::ostringstream md;
  md << "# Layout " << (layouts.size() > 1 ? "comparison" : "check") << "\n\n"
     << "Camera `" << camera_path << "`, envelope `" << envelope_path
     << "`: " << e.distances_m.size() << " distances x " << e.bearings_deg.size()
     << " bearings x " << e.elevations_deg.size() << " elevations, " << e.trials_per_cell
     << " Monte-Carlo trials per cell, pixel sigma " << F(e.pixel_sigma_px)
     << " px, pointing jitter " << F(e.pointing_jitter_deg) << " deg, seed " << e.seed
     << ". Solver: RPnP + refinement (dockbench pose). Gross: rotation error > 10 "
        "deg.\n\n";
  md << "## Summary\n\n| layout | lights | planar | verdict | symmetric relabelings | "
        "usable range (m) |"
        " rot RMS at max range (deg) | bound (deg) | gross at max range | with prior |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& in : layouts) {
    const auto& r = in.result;
    const auto rows = SummarizeByDistance(r);
    const DistanceSummary& far = rows.back();
    std::string ranges;
    for (std::size_t w = 0; w < e.water.size(); ++w)
      ranges += (w ? ", " : "") + e.water[w].name + " " + F(r.max_usable_range_m[w], 1);
    md << "| " << r.layout_name << " (`" << in.layout_path << "`) | " << r.num_lights
       << " | " << (r.planar ? "yes" : "no") << " | "
       << (e.requirements.empty() ? "no requirements" : (r.pass ? "PASS" : "FAIL"))
       << " | " << r.symmetry.surviving
       << (r.symmetry.correspondence_ambiguous ? " (ambiguous)" : "") << " | " << ranges
       << " | " << F(far.rotation_rms_deg) << " | " << F(far.crlb_rotation_deg) << " | "
       << F(100 * far.gross_rate, 1) << "% | "
       << (e.attitude_prior_sigma_deg ? F(100 * far.gross_rate_with_prior, 1) + "%" : "-")
       << " |\n";
  }
  for (const auto& in : layouts) {
    const auto& r = in.result;
    md << "\n## " << r.layout_name << "\n\n**Symmetry** (tolerance "
       << F(r.symmetry.tolerance_mm, 1) << " mm): " << r.symmetry.explanation << ".\n";
    int unobservable = 0;
    for (const auto& c : r.cells) unobservable += c.crlb_unobservable;
    if (unobservable > 0)
      md << "\n**Unobservable**: in " << unobservable << " of " << r.cells.size()
         << " cells the pose is not determined by these lights (a 1-sigma bound above 57 "
            "deg or beyond the "
            "range: near-degenerate geometry, such as lights nearly on a line); the "
            "bound is n/a there.\n";
    for (const auto& s : r.symmetry.symmetries) {
      md << "- rotation by " << F(s.angle_deg, 1) << " deg: light";
      const auto& ids = r.symmetry.light_ids;
      auto id = [&](int index) {
        return index < static_cast<int>(ids.size()) ? ids[index] : index;
      };
      for (std::size_t i = 0; i < s.permutation.size(); ++i)
        md << (i ? ", " : " ") << id(static_cast<int>(i)) << "->" << id(s.permutation[i]);
      md << (s.attributes_match ? " (attributes match: ambiguous)"
                                : " (broken by attributes)")
         << "\n";
    }
    md << "\n**Maximum usable range** (on-axis light at the detection threshold):";
    for (std::size_t w = 0; w < e.water.size(); ++w)
      md << " " << e.water[w].name << " (c = " << F(e.water[w].attenuation_per_m, 3)
         << "/m) " << F(r.max_usable_range_m[w], 1) << " m;";
    md << "\n\n| distance (m) | rot RMS (deg) | rot bound (deg) | pos RMS (mm) | pos "
          "bound (mm) | gross |"
          " gross with prior | cells usable | linearisation holds | min separation (px) "
          "| blob (px) |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& d : SummarizeByDistance(r))
      md << "| " << F(d.distance_m, 1) << " | " << F(d.rotation_rms_deg, 3) << " | "
         << F(d.crlb_rotation_deg, 3) << " | " << F(d.position_rms_mm, 1) << " | "
         << F(d.crlb_position_mm, 1) << " | " << F(100 * d.gross_rate, 1) << "% | "
         << (e.attitude_prior_sigma_deg ? F(100 * d.gross_rate_with_prior, 1) + "%" : "-")
         << " | " << d.usable_cells << "/" << d.cells << " | " << d.linearised_cells
         << "/" << d.cells << " | " << F(d.min_separation_px, 1) << " | "
         << F(d.max_blob_diameter_px, 1) << " |\n";
    md << "\nMeans over the bearings and elevations of each distance. Where the "
          "linearisation does "
          "not hold (gross trials, or the Monte-Carlo RMS more than 20 % from the bound) "
          "the bound "
          "is optimistic and the Monte-Carlo figures are the ones to use.\n";
    if (!e.requirements.empty()) {
      md << "\n**Requirements**:\n";
      for (std::size_t q = 0; q < e.requirements.size(); ++q) {
        const auto& rq = e.requirements[q];
        md << "- " << q + 1 << ": from " << F(rq.min_range_m, 1) << " to "
           << F(rq.range_m, 1) << " m, position <= " << F(rq.max_position_error_mm, 1)
           << " mm and rotation <= " << F(rq.max_rotation_error_deg, 2) << " deg with "
           << F(100 * rq.confidence, 0) << "% confidence\n";
      }
      if (r.failures.empty())
        md << "\nAll cells meet them.\n";
      else {
        md << "\nFailing cells (" << r.failures.size() << "):\n";
        for (std::size_t i = 0; i < r.failures.size() && i < 50; ++i)
          md << "- " << r.failures[i] << "\n";
        if (r.failures.size() > 50)
          md << "- ... and " << r.failures.size() - 50 << " more (report.json)\n";
      }
    }
  }
  if (plots)
    md << "\n## Plots\n\n![rotation error against "
          "distance](plots/rotation_vs_distance.png)\n\n"
          "![minimum separation against distance](plots/separation_vs_distance.png)\n\n"
          "Heat maps of the rotation RMS over bearing and distance: "
          "plots/heatmap_<layout>.png.\n";
  return md.str();
}

nlohmann::json Json(const std::vector<LayoutReportInput>& layouts, const Envelope& e) {
  nlohmann::json j;
  j["seed"] = e.seed;
  j["trials_per_cell"] = e.trials_per_cell;
  j["pixel_sigma_px"] = e.pixel_sigma_px;
  j["layouts"] = nlohmann::json::array();
  for (const auto& in : layouts) {
    const auto& r = in.result;
    nlohmann::json lj;
    lj["name"] = r.layout_name;
    lj["path"] = in.layout_path;
    lj["lights"] = r.num_lights;
    lj["planar"] = r.planar;
    lj["pass"] = r.pass;
    lj["failures"] = r.failures;
    lj["symmetry"] = {{"tolerance_mm", r.symmetry.tolerance_mm},
                      {"geometric", r.symmetry.symmetries.size()},
                      {"surviving", r.symmetry.surviving},
                      {"correspondence_ambiguous", r.symmetry.correspondence_ambiguous},
                      {"explanation", r.symmetry.explanation}};
    nlohmann::json ranges = nlohmann::json::object();
    for (std::size_t w = 0; w < e.water.size(); ++w)
      ranges[e.water[w].name] = Num(r.max_usable_range_m[w]);
    lj["max_usable_range_m"] = ranges;
    lj["cells"] = nlohmann::json::array();
    for (const auto& c : r.cells) {
      const auto& d = c.detectability;
      lj["cells"].push_back({{"distance_m", c.distance_m},
                             {"bearing_deg", c.bearing_deg},
                             {"elevation_deg", c.elevation_deg},
                             {"crlb_unobservable", c.crlb_unobservable},
                             {"crlb_rotation_deg", Num(c.crlb_rotation_deg)},
                             {"crlb_position_mm", Num(c.crlb_position_mm)},
                             {"trials", c.trials},
                             {"solved", c.solved},
                             {"rotation_rms_deg", Num(c.rotation_rms_deg)},
                             {"rotation_p95_deg", Num(c.rotation_p95_deg)},
                             {"position_rms_mm", Num(c.position_rms_mm)},
                             {"position_p95_mm", Num(c.position_p95_mm)},
                             {"gross_rate", Num(c.gross_rate)},
                             {"gross_rate_with_prior",
                              c.gross_rate_with_prior < 0 ? nlohmann::json(nullptr)
                                                          : Num(c.gross_rate_with_prior)},
                             {"linearisation_holds", c.linearisation_holds},
                             {"in_image", d.in_image},
                             {"facing", d.facing},
                             {"detected", d.detected},
                             {"min_separation_px", Num(d.min_separation_px)},
                             {"blob_diameter_px", Num(d.blob_diameter_px)},
                             {"min_irradiance", Num(d.min_irradiance)},
                             {"separable", d.separable}});
    }
    j["layouts"].push_back(lj);
  }
  return j;
}

std::string Csv(const std::vector<LayoutReportInput>& layouts) {
  std::ostringstream csv;
  csv << "layout,distance_m,bearing_deg,elevation_deg,crlb_rotation_deg,crlb_position_mm,"
         "trials,solved,"
         "rotation_rms_deg,rotation_p95_deg,position_rms_mm,position_p95_mm,gross_rate,"
         "gross_rate_with_prior,"
         "linearisation_holds,in_image,facing,detected,min_separation_px,blob_diameter_"
         "px,min_irradiance\n";
  for (const auto& in : layouts)
    for (const auto& c : in.result.cells) {
      const auto& d = c.detectability;
      csv << in.result.layout_name << "," << F(c.distance_m, 3) << ","
          << F(c.bearing_deg, 3) << "," << F(c.elevation_deg, 3) << ","
          << F(c.crlb_rotation_deg, 6) << "," << F(c.crlb_position_mm, 6) << ","
          << c.trials << "," << c.solved << "," << F(c.rotation_rms_deg, 6) << ","
          << F(c.rotation_p95_deg, 6) << "," << F(c.position_rms_mm, 6) << ","
          << F(c.position_p95_mm, 6) << "," << F(c.gross_rate, 6) << ","
          << (c.gross_rate_with_prior < 0 ? "" : F(c.gross_rate_with_prior, 6)) << ","
          << (c.linearisation_holds ? 1 : 0) << "," << d.in_image << "," << d.facing
          << "," << d.detected << "," << F(d.min_separation_px, 3) << ","
          << F(d.blob_diameter_px, 3) << "," << F(d.min_irradiance, 9) << "\n";
    }
  return csv.str();
}

std::string SafeName(const std::string& s) {
  std::string out;
  for (char c : s)
    out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  return out.empty() ? "layout" : out;
}

bool WritePlots(const std::vector<LayoutReportInput>& layouts, const fs::path& dir,
                std::string* error) {
  fs::create_directories(dir);
  std::ostringstream dist;
  for (const auto& in : layouts) {
    dist << "# " << in.result.layout_name
         << ": distance_m mc_rot_rms_deg crlb_rot_deg min_separation_px blob_px\n";
    for (const auto& d : SummarizeByDistance(in.result))
      dist << F(d.distance_m, 3) << " " << F(d.rotation_rms_deg, 6) << " "
           << F(d.crlb_rotation_deg, 6) << " " << F(d.min_separation_px, 3) << " "
           << F(d.max_blob_diameter_px, 3) << "\n";
    dist << "\n\n";
  }
  std::ofstream(dir / "by_distance.dat") << dist.str();
  std::ostringstream gp;
  for (const char* term : {"pngcairo size 900,600", "svg size 900,600"}) {
    const std::string ext = std::string(term).rfind("png", 0) == 0 ? "png" : "svg";
    gp << "set terminal " << term << "\nset grid\nset key outside right\nset logscale y\n"
       << "set output 'rotation_vs_distance." << ext << "'\nset xlabel 'distance (m)'\n"
       << "set ylabel 'rotation error (deg)'\nplot ";
    for (std::size_t i = 0; i < layouts.size(); ++i)
      gp << (i ? ", " : "") << "'by_distance.dat' index " << i
         << " using 1:2 with linespoints title '"
         << SafeName(layouts[i].result.layout_name)
         << " Monte Carlo', 'by_distance.dat' index " << i
         << " using 1:3 with lines dashtype 2 title '"
         << SafeName(layouts[i].result.layout_name) << " bound'";
    gp << "\nset output 'separation_vs_distance." << ext
       << "'\nset ylabel 'pixels'\nplot ";
    for (std::size_t i = 0; i < layouts.size(); ++i)
      gp << (i ? ", " : "") << "'by_distance.dat' index " << i
         << " using 1:4 with linespoints title '"
         << SafeName(layouts[i].result.layout_name) << " min separation'";
    gp << ", 'by_distance.dat' index 0 using 1:5 with lines dashtype 2 title 'blob "
          "diameter'\nunset logscale y\n";
    for (const auto& in : layouts) {
      const std::string name = SafeName(in.result.layout_name);
      std::ostringstream heat;
      // Mean over the elevations that solved, per (bearing, distance); NaN
      // (drawn grey: n/a) where none did: a cell where the station does not
      // fit the image or no trial solved is not an error of 0 deg.
      std::map<std::pair<double, double>, std::pair<double, int>> cells;
      for (const auto& c : in.result.cells) {
        auto& v = cells[{c.bearing_deg, c.distance_m}];
        if (!std::isfinite(c.rotation_rms_deg)) continue;
        v.first += c.rotation_rms_deg;
        v.second += 1;
      }
      double last_bearing = std::nan("");
      for (const auto& [key, v] : cells) {
        if (std::isfinite(last_bearing) && key.first != last_bearing) heat << "\n";
        last_bearing = key.first;
        heat << F(key.first, 3) << " " << F(key.second, 3) << " "
             << (v.second > 0 ? F(v.first / v.second, 6) : std::string("NaN")) << "\n";
      }
      std::ofstream(dir / ("heatmap_" + name + ".dat")) << heat.str();
      gp << "set output 'heatmap_" << name << "." << ext
         << "'\nset view map\nset xlabel 'bearing (deg)'\n"
         << "set ylabel 'distance (m)'\nset cblabel 'rotation RMS (deg)'\nset title '"
         << name << " (grey: n/a, the station unusable there)'\n"
         << "set object 1 rectangle from graph 0, graph 0 to graph 1, graph 1 behind "
            "fillcolor rgb 'gray75' fillstyle solid noborder\n"
         << "splot 'heatmap_" << name
         << ".dat' using 1:2:3 with pm3d notitle\nunset title\nunset object 1\n";
    }
  }
  std::ofstream(dir / "plots.gp") << gp.str();
  return io::RunGnuplot("gnuplot", dir.string(), "plots.gp", error);
}

}  // namespace

bool FillLayoutReport(const std::vector<LayoutReportInput>& layouts,
                      const Envelope& envelope, const std::string& camera_path,
                      const std::string& envelope_path, const std::string& dir,
                      bool plots, std::vector<std::string>* notes, std::string* error) {
  const fs::path tmp(dir);
  bool have_plots = false;
  if (plots) {
    if (!io::ProgramOnPath("gnuplot")) {
      if (notes) notes->push_back("gnuplot not found: no plots written");
    } else if (!WritePlots(layouts, tmp / "plots", error)) {
      return false;
    } else {
      have_plots = true;
    }
  }
  std::ofstream md(tmp / "report.md"), js(tmp / "report.json"), csv(tmp / "cells.csv");
  md << Markdown(layouts, envelope, camera_path, envelope_path, have_plots);
  js << io::JsonText(Json(layouts, envelope), 2) << "\n";
  csv << Csv(layouts);
  md.close();
  js.close();
  csv.close();
  if (!md || !js || !csv) {
    *error = dir + ": write failed";
    return false;
  }
  return true;
}

bool WriteLayoutReport(const std::vector<LayoutReportInput>& layouts,
                       const Envelope& envelope, const std::string& camera_path,
                       const std::string& envelope_path, const std::string& out_dir,
                       bool plots, std::vector<std::string>* notes, std::string* error) {
  return io::WriteDirectoryAtomically(
      out_dir,
      [&](const std::string& staging, std::string* why) {
        return FillLayoutReport(layouts, envelope, camera_path, envelope_path, staging,
                                plots, notes, why);
      },
      error);
}

}  // namespace dockbench::layout
