#include "dockbench/layout/envelope.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dockbench/io/file_util.h"
#include "dockbench/io/yaml_fields.h"

namespace dockbench::layout {
namespace {

using io::yaml_util::AsFinite;
using io::yaml_util::AsFiniteList;
using io::yaml_util::AsInt;
using io::yaml_util::AsString;
using io::yaml_util::FieldError;
using io::yaml_util::HasValue;
using io::yaml_util::Required;

// Either a list of values or {min, max, count} (count >= 1, evenly spaced).
std::vector<double> Grid(const YAML::Node& n, const std::string& field) {
  std::vector<double> out;
  if (n.IsSequence()) {
    out = AsFiniteList(n, field);
  } else if (n.IsMap()) {
    const double lo = AsFinite(Required(n, "min", field), field + ".min");
    const double hi = AsFinite(Required(n, "max", field), field + ".max");
    const int count = AsInt(Required(n, "count", field), field + ".count");
    if (count < 1 || count > 1000)
      throw FieldError{field + ".count", "must be in [1, 1000]"};
    if (hi < lo) throw FieldError{field, "max is below min"};
    for (int i = 0; i < count; ++i)
      out.push_back(count == 1 ? lo : lo + (hi - lo) * i / (count - 1));
  } else {
    throw FieldError{field, "expected a list or {min, max, count}"};
  }
  if (out.empty()) throw FieldError{field, "the envelope is empty"};
  return out;
}

double Positive(const YAML::Node& n, const std::string& field) {
  const double v = AsFinite(n, field);
  if (!(v > 0.0)) throw FieldError{field, "must be positive"};
  return v;
}

}  // namespace

std::optional<Envelope> ParseEnvelopeYaml(const std::string& text,
                                          const std::string& source, std::string* error) {
  return io::yaml_util::ParseReporting(source, error, [&]() {
    const YAML::Node root = io::yaml_util::LoadYaml(text);
    if (!root.IsMap()) throw FieldError{"(root)", "expected a mapping"};
    io::yaml_util::RejectUnknownKeys(
        root,
        {"distances_m", "bearings_deg", "elevations_deg", "pointing_jitter_deg",
         "pixel_sigma_px", "trials_per_cell", "seed", "attitude_prior_sigma_deg", "water",
         "light", "detection", "requirements"},
        "");
    Envelope e;
    e.distances_m = Grid(Required(root, "distances_m", ""), "distances_m");
    for (double d : e.distances_m) {
      if (!(d > 0.0)) throw FieldError{"distances_m", "distances must be positive"};
      if (d > 10000.0) throw FieldError{"distances_m", "distances above 10 km"};
    }
    e.bearings_deg = HasValue(root, "bearings_deg")
                         ? Grid(root["bearings_deg"], "bearings_deg")
                         : std::vector<double>{0.0};
    e.elevations_deg = HasValue(root, "elevations_deg")
                           ? Grid(root["elevations_deg"], "elevations_deg")
                           : std::vector<double>{0.0};
    for (double b : e.bearings_deg)
      if (std::abs(b) >= 90.0)
        throw FieldError{
            "bearings_deg",
            "must be within (-90, 90): the station is approached from its front"};
    for (double el : e.elevations_deg)
      if (std::abs(el) >= 90.0)
        throw FieldError{"elevations_deg", "must be within (-90, 90)"};
    if (HasValue(root, "pointing_jitter_deg")) {
      e.pointing_jitter_deg =
          AsFinite(root["pointing_jitter_deg"], "pointing_jitter_deg");
      if (e.pointing_jitter_deg < 0.0 || e.pointing_jitter_deg > 90.0)
        throw FieldError{"pointing_jitter_deg", "must be in [0, 90]"};
    }
    if (HasValue(root, "pixel_sigma_px")) {
      e.pixel_sigma_px = Positive(root["pixel_sigma_px"], "pixel_sigma_px");
      if (e.pixel_sigma_px > 1000.0)
        throw FieldError{"pixel_sigma_px", "above 1000 px: no light would be found"};
    }
    if (HasValue(root, "trials_per_cell")) {
      e.trials_per_cell = AsInt(root["trials_per_cell"], "trials_per_cell");
      if (e.trials_per_cell < 1 || e.trials_per_cell > 1000000)
        throw FieldError{"trials_per_cell", "must be in [1, 1e6]"};
    }
    if (HasValue(root, "seed")) e.seed = io::yaml_util::AsSeed(root["seed"], "seed");
    if (HasValue(root, "attitude_prior_sigma_deg"))
      e.attitude_prior_sigma_deg =
          Positive(root["attitude_prior_sigma_deg"], "attitude_prior_sigma_deg");
    if (HasValue(root, "water")) {
      const YAML::Node w = root["water"];
      if (!w.IsSequence() || w.size() == 0)
        throw FieldError{"water", "expected a non-empty list"};
      for (std::size_t i = 0; i < w.size(); ++i) {
        const std::string f = "water[" + std::to_string(i) + "]";
        io::yaml_util::RejectUnknownKeys(w[i], {"name", "attenuation_per_m"}, f);
        WaterType t;
        t.name = AsString(Required(w[i], "name", f), f + ".name");
        t.attenuation_per_m =
            AsFinite(Required(w[i], "attenuation_per_m", f), f + ".attenuation_per_m");
        if (t.attenuation_per_m < 0.0 || t.attenuation_per_m > 10.0)
          throw FieldError{f + ".attenuation_per_m",
                           "not physical (expected 0 to 10 per metre)"};
        e.water.push_back(t);
      }
    } else {
      e.water.push_back({"clear", 0.05});
    }
    if (HasValue(root, "light")) {
      const YAML::Node l = root["light"];
      io::yaml_util::RejectUnknownKeys(
          l, {"relative_intensity", "diameter_mm", "emission_half_angle_deg"}, "light");
      if (HasValue(l, "relative_intensity"))
        e.light_relative_intensity =
            Positive(l["relative_intensity"], "light.relative_intensity");
      if (HasValue(l, "diameter_mm"))
        e.light_diameter_mm = Positive(l["diameter_mm"], "light.diameter_mm");
      if (HasValue(l, "emission_half_angle_deg")) {
        e.emission_half_angle_deg =
            Positive(l["emission_half_angle_deg"], "light.emission_half_angle_deg");
        if (e.emission_half_angle_deg > 180.0)
          throw FieldError{"light.emission_half_angle_deg", "must be <= 180"};
      }
    }
    if (HasValue(root, "detection")) {
      const YAML::Node d = root["detection"];
      io::yaml_util::RejectUnknownKeys(d, {"threshold", "min_blob_px"}, "detection");
      if (HasValue(d, "threshold"))
        e.detection_threshold = Positive(d["threshold"], "detection.threshold");
      if (HasValue(d, "min_blob_px"))
        e.min_blob_px = Positive(d["min_blob_px"], "detection.min_blob_px");
    }
    if (HasValue(root, "requirements")) {
      const YAML::Node r = root["requirements"];
      if (!r.IsSequence()) throw FieldError{"requirements", "expected a list"};
      for (std::size_t i = 0; i < r.size(); ++i) {
        const std::string f = "requirements[" + std::to_string(i) + "]";
        io::yaml_util::RejectUnknownKeys(
            r[i],
            {"min_range_m", "range_m", "max_position_error_mm", "max_rotation_error_deg",
             "confidence"},
            f);
        Requirement q;
        q.range_m = Positive(Required(r[i], "range_m", f), f + ".range_m");
        if (HasValue(r[i], "min_range_m")) {
          q.min_range_m = AsFinite(r[i]["min_range_m"], f + ".min_range_m");
          if (q.min_range_m < 0.0 || q.min_range_m > q.range_m)
            throw FieldError{f + ".min_range_m", "must be in [0, range_m]"};
        }
        q.max_position_error_mm = Positive(Required(r[i], "max_position_error_mm", f),
                                           f + ".max_position_error_mm");
        q.max_rotation_error_deg = Positive(Required(r[i], "max_rotation_error_deg", f),
                                            f + ".max_rotation_error_deg");
        if (HasValue(r[i], "confidence")) {
          q.confidence = AsFinite(r[i]["confidence"], f + ".confidence");
          if (!(q.confidence > 0.0 && q.confidence < 1.0))
            throw FieldError{f + ".confidence", "must be in (0, 1)"};
        }
        // The same tolerance as the check's: a requirement that applies to
        // no cell would pass whatever the layout does.
        bool covers = false;
        for (double d : e.distances_m)
          covers = covers || (d <= q.range_m + 1e-9 && d >= q.min_range_m - 1e-9);
        if (!covers) {
          std::ostringstream why;
          why << "covers no distance of the envelope (" << q.min_range_m << " to "
              << q.range_m << " m; distances_m "
              << *std::min_element(e.distances_m.begin(), e.distances_m.end()) << " to "
              << *std::max_element(e.distances_m.begin(), e.distances_m.end())
              << " m): it would pass whatever the layout";
          throw FieldError{f, why.str()};
        }
        e.requirements.push_back(q);
      }
    }
    std::string why;
    if (!e.CheckSize(&why)) throw FieldError{"", why};
    return e;
  });
}

bool Envelope::CheckSize(std::string* error) const {
  const std::uint64_t cells =
      std::uint64_t(distances_m.size()) * bearings_deg.size() * elevations_deg.size();
  if (cells > std::uint64_t(kMaxEnvelopeCells)) {
    if (error)
      *error = "distances_m x bearings_deg x elevations_deg: " + std::to_string(cells) +
               " cells, more than " + std::to_string(kMaxEnvelopeCells);
    return false;
  }
  if (trials_per_cell < 1 || trials_per_cell > 1000000) {
    if (error) *error = "trials_per_cell: must be in [1, 1e6]";
    return false;
  }
  if (cells * std::uint64_t(trials_per_cell) > std::uint64_t(kMaxEnvelopeTrials)) {
    if (error)
      *error = "trials_per_cell: " + std::to_string(cells) + " cells x " +
               std::to_string(trials_per_cell) + " trials is more than " +
               std::to_string(kMaxEnvelopeTrials) + " solver trials";
    return false;
  }
  return true;
}

std::optional<Envelope> ReadEnvelopeFile(const std::string& path, std::string* error) {
  const auto text = io::ReadTextFile(path, error);
  if (!text) return std::nullopt;
  return ParseEnvelopeYaml(*text, path, error);
}

}  // namespace dockbench::layout
