#include "dockbench/layout/design_json.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "dockbench/io/json_text.h"
#include "dockbench/io/report_format.h"

namespace dockbench::layout {
namespace {

using nlohmann::json;
json Num(double v) { return io::report_format::Number(v); }

// JSON has no infinity: null stands for the field's "none" (infinite for
// the bounds and margins, NaN for a Monte Carlo not run).
double Get(const json& j, const char* key, double if_null) {
  const json& v = j.at(key);
  return v.is_null() ? if_null : v.get<double>();
}

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json ScoreJson(const DesignScore& s) {
  return {{"cruise_cells", s.cruise_cells},
          {"rotation_p95_deg", Num(s.rotation_p95_deg)},
          {"position_p95_mm", Num(s.position_p95_mm)},
          {"objective", Num(s.objective)},
          {"symmetry_margin_mm", Num(s.symmetry_margin_mm)},
          {"symmetry_margin_sigma", Num(s.symmetry_margin_sigma)},
          {"final_cells", s.final_cells},
          {"final_covered", s.final_covered},
          {"final_coverage", Num(s.final_coverage)},
          {"dead_light_objective", Num(s.dead_light_objective)},
          {"dead_light_id", s.dead_light_id},
          {"dead_light_ratio", Num(s.dead_light_ratio)},
          {"placement_violation_mm", Num(s.placement_violation_mm)},
          {"feasible", s.feasible},
          {"violations", s.violations},
          {"monte_carlo_trials", s.monte_carlo_trials},
          {"mc_rotation_p95_deg", Num(s.mc_rotation_p95_deg)},
          {"mc_position_p95_mm", Num(s.mc_position_p95_mm)},
          {"mc_objective", Num(s.mc_objective)}};
}

DesignScore ScoreOf(const json& j) {
  DesignScore s;
  s.cruise_cells = io::JsonInt(j.at("cruise_cells"), "cruise_cells");
  s.rotation_p95_deg = Get(j, "rotation_p95_deg", kInf);
  s.position_p95_mm = Get(j, "position_p95_mm", kInf);
  s.objective = Get(j, "objective", kInf);
  s.symmetry_margin_mm = Get(j, "symmetry_margin_mm", kInf);
  s.symmetry_margin_sigma = Get(j, "symmetry_margin_sigma", kInf);
  s.final_cells = io::JsonInt(j.at("final_cells"), "final_cells");
  s.final_covered = io::JsonInt(j.at("final_covered"), "final_covered");
  s.final_coverage = Get(j, "final_coverage", kNaN);
  s.dead_light_objective = Get(j, "dead_light_objective", kInf);
  s.dead_light_id = io::JsonInt(j.at("dead_light_id"), "dead_light_id");
  s.dead_light_ratio = Get(j, "dead_light_ratio", kInf);
  s.placement_violation_mm = Get(j, "placement_violation_mm", kInf);
  s.feasible = j.at("feasible").get<bool>();
  s.violations = j.at("violations").get<std::vector<std::string>>();
  s.monte_carlo_trials = io::JsonInt(j.at("monte_carlo_trials"), "monte_carlo_trials");
  s.mc_rotation_p95_deg = Get(j, "mc_rotation_p95_deg", kNaN);
  s.mc_position_p95_mm = Get(j, "mc_position_p95_mm", kNaN);
  s.mc_objective = Get(j, "mc_objective", kNaN);
  return s;
}

json CandidateJson(const DesignCandidate& c) {
  json lights = json::array();
  for (const auto& l : c.layout.landmarks)
    lights.push_back({{"id", l.id},
                      {"position_mm",
                       {l.position_in_station_mm.x(), l.position_in_station_mm.y(),
                        l.position_in_station_mm.z()}},
                      {"colour", l.colour},
                      {"emission_half_angle_deg", l.emission_half_angle_deg}});
  return {{"name", c.layout.name},
          {"num_lights", c.num_lights},
          {"start_index", c.start_index},
          {"placed", c.placed},
          {"evaluations", c.evaluations},
          {"score", ScoreJson(c.score)},
          {"lights", lights}};
}

}  // namespace

std::string DesignCandidateJson(const DesignCandidate& candidate) {
  return io::JsonText(CandidateJson(candidate));
}

std::optional<DesignCandidate> ParseDesignCandidateJson(const std::string& text,
                                                        std::string* error) {
  try {
    const json j = json::parse(text);
    DesignCandidate c;
    c.layout.name = j.at("name").get<std::string>();
    c.num_lights = io::JsonInt(j.at("num_lights"), "num_lights");
    c.start_index = io::JsonInt(j.at("start_index"), "start_index");
    c.placed = j.at("placed").get<bool>();
    c.evaluations = io::JsonInt(j.at("evaluations"), "evaluations");
    c.score = ScoreOf(j.at("score"));
    for (const json& l : j.at("lights")) {
      Landmark m;
      m.id = io::JsonInt(l.at("id"), "id");
      const auto p = l.at("position_mm").get<std::vector<double>>();
      if (p.size() != 3) throw std::runtime_error("position_mm: expected 3 numbers");
      m.position_in_station_mm = Eigen::Vector3d(p[0], p[1], p[2]);
      m.colour = l.at("colour").get<std::string>();
      m.emission_half_angle_deg = l.at("emission_half_angle_deg").get<double>();
      c.layout.landmarks.push_back(m);
    }
    return c;
  } catch (const std::exception& e) {
    if (error) *error = std::string("design candidate JSON: ") + e.what();
    return std::nullopt;
  }
}

std::string DesignResultJson(const DesignProblem& problem, const DesignResult& result) {
  json j = {{"spec", problem.spec_source},
            {"cameras", problem.camera_sources},
            {"envelope", problem.envelope_source},
            {"seed", problem.spec.seed},
            {"objective", DesignObjectiveName(problem.spec.objective)},
            {"starts", result.starts},
            {"evaluations", result.evaluations}};
  j["ranked"] = json::array();
  for (const auto& c : result.ranked) j["ranked"].push_back(CandidateJson(c));
  j["best_per_count"] = json::array();
  for (const auto& c : result.best_per_count)
    j["best_per_count"].push_back(CandidateJson(c));
  j["start"] = result.start ? CandidateJson(*result.start) : json(nullptr);
  return io::JsonText(j, 1);
}

}  // namespace dockbench::layout
