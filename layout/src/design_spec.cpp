#include "dockbench/layout/design_spec.h"

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "design_placement.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/io/file_util.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/io/yaml_fields.h"

namespace dockbench::layout {
namespace {

using io::yaml_util::AsFinite;
using io::yaml_util::AsInt;
using io::yaml_util::AsString;
using io::yaml_util::FieldError;
using io::yaml_util::HasValue;
using io::yaml_util::Required;

double InRange(const YAML::Node& n, const std::string& field, double lo, double hi) {
  const double v = AsFinite(n, field);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream why;
    why << "must be in [" << lo << ", " << hi << "]";
    throw FieldError{field, why.str()};
  }
  return v;
}

int IntInRange(const YAML::Node& n, const std::string& field, int lo, int hi) {
  const int v = AsInt(n, field);
  if (v < lo || v > hi)
    throw FieldError{
        field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"};
  return v;
}

// A number or {min, max}.
void ReadRange(const YAML::Node& n, const std::string& field, double lo, double hi,
               double* min, double* max) {
  if (n.IsMap()) {
    io::yaml_util::RejectUnknownKeys(n, {"min", "max"}, field);
    *min = InRange(Required(n, "min", field), field + ".min", lo, hi);
    *max = InRange(Required(n, "max", field), field + ".max", lo, hi);
    if (*max < *min) throw FieldError{field, "max is below min"};
  } else {
    *min = *max = InRange(n, field, lo, hi);
  }
}

DesignObjective ObjectiveOf(const YAML::Node& n) {
  const std::string s = AsString(n, "objective");
  if (s == "rotation_p95") return DesignObjective::kRotationP95;
  if (s == "position_p95") return DesignObjective::kPositionP95;
  throw FieldError{"objective", "'" + s + "': expected rotation_p95 or position_p95"};
}

void ReadPlacement(const YAML::Node& p, DesignSpec* s) {
  io::yaml_util::RejectUnknownKeys(p, {"radius_mm", "max_height_mm", "keep_out"},
                                   "placement");
  ReadRange(Required(p, "radius_mm", "placement"), "placement.radius_mm", 1.0, 1e5,
            &s->min_radius_mm, &s->max_radius_mm);
  if (HasValue(p, "max_height_mm"))
    s->max_height_mm = InRange(p["max_height_mm"], "placement.max_height_mm", 0.0, 1e5);
  if (!HasValue(p, "keep_out")) return;
  const YAML::Node k = p["keep_out"];
  if (!k.IsSequence()) throw FieldError{"placement.keep_out", "expected a list"};
  if (k.size() > 100) throw FieldError{"placement.keep_out", "more than 100 zones"};
  for (std::size_t i = 0; i < k.size(); ++i) {
    const std::string f = "placement.keep_out[" + std::to_string(i) + "]";
    io::yaml_util::RejectUnknownKeys(k[i], {"centre_mm", "radius_mm"}, f);
    const auto c =
        io::yaml_util::AsFiniteList(Required(k[i], "centre_mm", f), f + ".centre_mm");
    if (c.size() != 2) throw FieldError{f + ".centre_mm", "expected [x, y]"};
    for (double v : c)
      if (std::abs(v) > 1e5) throw FieldError{f + ".centre_mm", "beyond 100 m"};
    KeepOutZone z;
    z.centre_mm = Eigen::Vector2d(c[0], c[1]);
    z.radius_mm = InRange(Required(k[i], "radius_mm", f), f + ".radius_mm", 0.0, 1e5);
    s->keep_out.push_back(z);
  }
}

void ReadConstraints(const YAML::Node& c, DesignSpec* s) {
  io::yaml_util::RejectUnknownKeys(
      c, {"symmetry_margin_sigma", "final_approach_coverage", "dead_light_ratio"},
      "constraints");
  if (HasValue(c, "symmetry_margin_sigma"))
    s->min_symmetry_margin_sigma =
        InRange(c["symmetry_margin_sigma"], "constraints.symmetry_margin_sigma", 0, 1e3);
  if (HasValue(c, "final_approach_coverage"))
    s->min_final_approach_coverage = InRange(
        c["final_approach_coverage"], "constraints.final_approach_coverage", 0.0, 1.0);
  if (HasValue(c, "dead_light_ratio")) {
    s->max_dead_light_ratio =
        InRange(c["dead_light_ratio"], "constraints.dead_light_ratio", 0.0, 1e6);
    if (s->max_dead_light_ratio > 0.0 && s->max_dead_light_ratio < 1.0)
      throw FieldError{"constraints.dead_light_ratio",
                       "below 1: losing a light never makes the pose better"};
  }
}

void ReadSearch(const YAML::Node& b, DesignSpec* s) {
  io::yaml_util::RejectUnknownKeys(
      b, {"seed", "starts", "iterations", "finalists", "finalist_trials"}, "search");
  if (HasValue(b, "seed")) s->seed = io::yaml_util::AsSeed(b["seed"], "search.seed");
  if (HasValue(b, "starts"))
    s->starts = IntInRange(b["starts"], "search.starts", 1, kMaxDesignStarts);
  if (HasValue(b, "iterations"))
    s->iterations =
        IntInRange(b["iterations"], "search.iterations", 0, kMaxDesignIterations);
  if (HasValue(b, "finalists"))
    s->finalists = IntInRange(b["finalists"], "search.finalists", 1, kMaxDesignFinalists);
  if (HasValue(b, "finalist_trials"))
    s->finalist_trials =
        IntInRange(b["finalist_trials"], "search.finalist_trials", 1, 1000000);
}

struct SpecFiles {
  std::vector<std::string> cameras;
  std::string envelope, start;  // as written in the spec
};

DesignSpec ParseSpec(const YAML::Node& root, SpecFiles* files) {
  if (!root.IsMap()) throw FieldError{"(root)", "expected a mapping"};
  io::yaml_util::RejectUnknownKeys(
      root,
      {"name", "camera", "cameras", "envelope", "start_layout", "lights", "placement",
       "min_spacing_mm", "colours", "colour_is_cue", "emission_half_angle_deg",
       "objective", "constraints", "search"},
      "");
  DesignSpec s;
  if (HasValue(root, "name")) s.name = AsString(root["name"], "name");
  if (HasValue(root, "camera") == HasValue(root, "cameras"))
    throw FieldError{"camera", "give camera (one file) or cameras (a list), not both"};
  if (HasValue(root, "camera")) {
    files->cameras = {AsString(root["camera"], "camera")};
  } else {
    const YAML::Node c = root["cameras"];
    if (!c.IsSequence() || c.size() == 0 || c.size() > kMaxDesignCameras)
      throw FieldError{"cameras", "expected a list of 1 to " +
                                      std::to_string(kMaxDesignCameras) +
                                      " camera files"};
    for (std::size_t i = 0; i < c.size(); ++i)
      files->cameras.push_back(AsString(c[i], "cameras[" + std::to_string(i) + "]"));
  }
  files->envelope = AsString(Required(root, "envelope", ""), "envelope");
  if (HasValue(root, "start_layout"))
    files->start = AsString(root["start_layout"], "start_layout");
  const YAML::Node lights = Required(root, "lights", "");
  double lo = 0, hi = 0;
  ReadRange(lights, "lights", 4, kMaxDesignLights, &lo, &hi);
  if (lo != std::floor(lo) || hi != std::floor(hi))
    throw FieldError{"lights", "expected whole numbers"};
  s.min_lights = static_cast<int>(lo);
  s.max_lights = static_cast<int>(hi);
  ReadPlacement(Required(root, "placement", ""), &s);
  if (HasValue(root, "min_spacing_mm"))
    s.min_spacing_mm = InRange(root["min_spacing_mm"], "min_spacing_mm", 1.0, 1e5);
  if (HasValue(root, "colours")) {
    const YAML::Node c = root["colours"];
    if (!c.IsSequence() || c.size() == 0 || c.size() > 16)
      throw FieldError{"colours", "expected a list of 1 to 16 colour names"};
    for (std::size_t i = 0; i < c.size(); ++i)
      s.colours.push_back(AsString(c[i], "colours[" + std::to_string(i) + "]"));
  }
  if (HasValue(root, "colour_is_cue")) {
    s.colour_is_cue = root["colour_is_cue"].as<bool>();
    if (s.colour_is_cue && s.colours.size() < 2)
      throw FieldError{"colour_is_cue", "needs at least two colours"};
  }
  if (HasValue(root, "emission_half_angle_deg"))
    s.emission_half_angle_deg =
        InRange(root["emission_half_angle_deg"], "emission_half_angle_deg", 1.0, 180.0);
  if (HasValue(root, "objective")) s.objective = ObjectiveOf(root["objective"]);
  if (HasValue(root, "constraints")) ReadConstraints(root["constraints"], &s);
  if (HasValue(root, "search")) ReadSearch(root["search"], &s);
  return s;
}

// Contradictions found before any work: a budget beyond the bounds, or more
// lights than the placement and spacing hold.
void CheckFeasible(const DesignProblem& p) {
  const DesignSpec& s = p.spec;
  const std::int64_t counts = s.max_lights - s.min_lights + 1;
  if (counts * s.starts > kMaxDesignStarts)
    throw FieldError{"search.starts", std::to_string(s.starts) + " starts x " +
                                          std::to_string(counts) +
                                          " light counts is more than " +
                                          std::to_string(kMaxDesignStarts)};
  const std::int64_t trials =
      s.finalist_trials > 0 ? s.finalist_trials : p.envelope.trials_per_cell;
  const std::int64_t cells = std::int64_t(p.envelope.NumCells()) * p.cameras.size();
  if ((s.finalists + 1) * trials * cells > kMaxEnvelopeTrials)
    throw FieldError{"search.finalist_trials",
                     "the finalists' Monte Carlo is more than " +
                         std::to_string(kMaxEnvelopeTrials) + " solver trials"};
  // The refinement's cost: per start, (iterations + 1) Jacobians of two
  // evaluations per parameter, each over every cell of every camera.
  const int per_light = 1 + (s.max_radius_mm > s.min_radius_mm) + (s.max_height_mm > 0.0);
  double bounds = 0.0;
  for (int n = s.min_lights; n <= s.max_lights; ++n)
    bounds += double(s.starts) * (s.iterations + 1) * 2.0 * per_light * n * cells;
  if (bounds > kMaxDesignCellBounds) {
    std::ostringstream why;
    why << "about " << bounds << " cell bounds (starts x iterations x parameters x cells)"
        << " is more than " << kMaxDesignCellBounds
        << " (some ten hours of one core): fewer starts or iterations, a coarser "
           "envelope, or split the search over light counts and run the parts on Dask";
    throw FieldError{"search", why.str()};
  }
  if (p.start && p.start->landmarks.size() > std::size_t(kMaxDesignLights))
    throw FieldError{"start_layout", std::to_string(p.start->landmarks.size()) +
                                         " lights, more than the " +
                                         std::to_string(kMaxDesignLights) +
                                         " a design compares"};
  const internal::PlacementSampler sampler(s);
  if (sampler.empty())
    throw FieldError{"placement.keep_out",
                     "every position the placement allows is inside a keep-out zone"};
  std::mt19937_64 rng(s.seed);
  const int placed = sampler.MostPlaced(s.min_lights, &rng);
  if (placed < s.min_lights) {
    std::ostringstream why;
    why << s.min_lights << " lights do not fit: the placement (radius " << s.min_radius_mm
        << " to " << s.max_radius_mm << " mm, keep-out zones " << s.keep_out.size()
        << ") holds at most about " << placed << " at " << s.min_spacing_mm
        << " mm spacing";
    throw FieldError{"lights", why.str()};
  }
}

std::string Beside(const std::string& spec_path, const std::string& relative) {
  const std::filesystem::path r(relative);
  if (r.is_absolute()) return relative;
  return (std::filesystem::path(spec_path).parent_path() / r).lexically_normal().string();
}

}  // namespace

const char* DesignObjectiveName(DesignObjective objective) {
  switch (objective) {
    case DesignObjective::kRotationP95:
      return "rotation_p95";
    case DesignObjective::kPositionP95:
      return "position_p95";
  }
  return "?";
}

namespace {

struct Texts {
  std::vector<std::string> cameras;
  std::string envelope, start;
};

// The problem from its spec and the texts of the files it names, each
// error naming `sources`' file.
std::optional<DesignProblem> Build(const DesignSpec& spec, const std::string& spec_source,
                                   const std::string& spec_text, const SpecFiles& sources,
                                   const Texts& texts, std::string* error) {
  DesignProblem p;
  p.spec = spec;
  p.spec_source = spec_source;
  p.camera_sources = sources.cameras;
  p.envelope_source = sources.envelope;
  p.start_source = sources.start;
  p.spec_text = spec_text;
  p.camera_texts = texts.cameras;
  p.envelope_text = texts.envelope;
  p.start_text = texts.start;
  if (texts.cameras.size() != sources.cameras.size()) {
    if (error)
      *error = spec_source + ": cameras: " + std::to_string(sources.cameras.size()) +
               " named, " + std::to_string(texts.cameras.size()) + " given";
    return std::nullopt;
  }
  for (std::size_t i = 0; i < texts.cameras.size(); ++i) {
    auto camera = io::ParseCameraYaml(texts.cameras[i], sources.cameras[i], error);
    if (!camera) return std::nullopt;
    p.cameras.push_back(*camera);
  }
  auto envelope = ParseEnvelopeYaml(texts.envelope, sources.envelope, error);
  if (!envelope) return std::nullopt;
  p.envelope = *envelope;
  if (!texts.start.empty()) {
    auto start = io::ParseLayoutYaml(texts.start, sources.start, error);
    if (!start) return std::nullopt;
    if (start->name.empty())
      start->name = std::filesystem::path(sources.start).stem().string();
    p.start = *start;
  }
  const bool ok = io::yaml_util::ParseReporting(spec_source, error, [&]() {
                    CheckFeasible(p);
                    return true;
                  }).has_value();
  if (!ok) return std::nullopt;
  return p;
}

std::optional<DesignSpec> ParseSpecText(const std::string& text,
                                        const std::string& source, SpecFiles* files,
                                        std::string* error) {
  return io::yaml_util::ParseReporting(
      source, error, [&]() { return ParseSpec(io::yaml_util::LoadYaml(text), files); });
}

}  // namespace

std::optional<DesignProblem> ParseDesignProblem(
    const std::string& spec_text, const std::string& spec_source,
    const std::vector<std::string>& camera_texts, const std::string& envelope_text,
    const std::string& start_text, std::string* error) {
  SpecFiles files;
  const auto spec = ParseSpecText(spec_text, spec_source, &files, error);
  if (!spec) return std::nullopt;
  if (!start_text.empty() && files.start.empty()) files.start = "start layout";
  return Build(*spec, spec_source, spec_text, files,
               {camera_texts, envelope_text, start_text}, error);
}

std::optional<DesignProblem> ReadDesignProblem(const std::string& spec_path,
                                               std::string* error) {
  const auto spec_text = io::ReadTextFile(spec_path, error);
  if (!spec_text) return std::nullopt;
  SpecFiles files;
  const auto spec = ParseSpecText(*spec_text, spec_path, &files, error);
  if (!spec) return std::nullopt;
  SpecFiles paths{{},
                  Beside(spec_path, files.envelope),
                  files.start.empty() ? "" : Beside(spec_path, files.start)};
  Texts texts;
  for (const auto& c : files.cameras) {
    paths.cameras.push_back(Beside(spec_path, c));
    const auto t = io::ReadTextFile(paths.cameras.back(), error);
    if (!t) return std::nullopt;
    texts.cameras.push_back(*t);
  }
  for (auto [path, text] : {std::pair{&paths.envelope, &texts.envelope},
                            std::pair{&paths.start, &texts.start}}) {
    if (path->empty()) continue;
    const auto t = io::ReadTextFile(*path, error);
    if (!t) return std::nullopt;
    *text = *t;
  }
  return Build(*spec, spec_path, *spec_text, paths, texts, error);
}

}  // namespace dockbench::layout
