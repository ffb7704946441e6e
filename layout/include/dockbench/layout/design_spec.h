// What a station's builder may choose and what the layout must achieve, for
// `dockbench layout design` (docs/layout-design.md has the file format): the
// camera (or cameras: the vehicles that will dock) and the approach
// envelope it is judged over (layout check's), how many
// lights, where they may go (a rim circle or an annulus, a raised mount,
// keep-out discs), their spacing and colours, the objective, the
// constraints, and the search's budget.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/layout/envelope.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"

namespace dockbench::layout {

enum class DesignObjective {
  kRotationP95,  // 95th percentile over the envelope's cells of the rotation error (deg)
  kPositionP95,  // the same for position (mm)
};
const char* DesignObjectiveName(DesignObjective objective);

// A disc in the ring plane no light may enter (the funnel's mouth, a bracket).
struct KeepOutZone {
  Eigen::Vector2d centre_mm = Eigen::Vector2d::Zero();  // station x, y
  double radius_mm = 0.0;
};

struct DesignSpec {
  std::string name;
  int min_lights = 8, max_lights = 8;
  // Lights at a distance from the station axis in [min_radius_mm,
  // max_radius_mm]: equal for a rim circle.
  double min_radius_mm = 0.0, max_radius_mm = 0.0;
  // A raised mount: a light may stand up to this far towards the camera
  // (station -z) off the ring plane. 0: all in the plane.
  double max_height_mm = 0.0;
  std::vector<KeepOutZone> keep_out;
  double min_spacing_mm = 100.0;  // between any two lights' centres
  // The colours the builder can fit; the first is every light's unless
  // colour_is_cue, when a light's colour is the search's to choose and a
  // relabeling that changes a colour does not count as a symmetry.
  std::vector<std::string> colours;
  bool colour_is_cue = false;
  double emission_half_angle_deg = 0.0;  // 0: the envelope's
  DesignObjective objective = DesignObjective::kRotationP95;
  // Constraints (a candidate that misses one is ranked after every one
  // that meets them all).
  double min_symmetry_margin_sigma = 3.0;    // the nearest relabeling, in pixel sigmas
  double min_final_approach_coverage = 0.0;  // share of final-approach cells, 0..1
  double max_dead_light_ratio = 0.0;  // worst one-dead objective / objective; 0: none
  // The search's budget.
  std::uint64_t seed = 1;
  int starts = 8;           // seeded random starts per number of lights
  int iterations = 25;      // local refinement (Ceres) iterations per start
  int finalists = 3;        // best candidates re-scored by the Monte Carlo
  int finalist_trials = 0;  // Monte-Carlo trials per cell; 0: the envelope's
};

// The bounds the file is held to: a search is at most this many starts in all
// and kMaxDesignCellBounds of refinement, and its Monte Carlo is bounded as
// layout check's envelope is.
constexpr int kMaxDesignLights = 64;
constexpr int kMaxDesignStarts = 10000;
constexpr int kMaxDesignIterations = 1000;
constexpr int kMaxDesignFinalists = 100;
constexpr int kMaxDesignCameras = 16;
// The refinement's budget in all: cell bounds (one light set's Cramer-Rao
// bound at one cell), about 4 us each on this machine's cores.
constexpr double kMaxDesignCellBounds = 1e10;

struct DesignProblem {
  DesignSpec spec;
  std::vector<CameraModel> cameras;  // at least one; a layout is judged by the worst
  Envelope envelope;
  std::optional<Layout> start;  // the layout to compare against, when given
  // Where each part came from (reports name them), and their texts, so that
  // the whole problem can be sent to another process (Dask) and rebuilt there.
  std::string spec_source, envelope_source, start_source;
  std::vector<std::string> camera_sources;
  std::string spec_text, envelope_text, start_text;
  std::vector<std::string> camera_texts;
};

// The spec file with the camera(s), envelope and start layout it names (paths
// relative to the spec's folder); nullopt and *error naming the file and field.
std::optional<DesignProblem> ReadDesignProblem(const std::string& spec_path,
                                               std::string* error);
// The same from the files' texts (start_text empty: none; a camera text per
// camera the spec names); the spec's own paths are then only names.
std::optional<DesignProblem> ParseDesignProblem(
    const std::string& spec_text, const std::string& spec_source,
    const std::vector<std::string>& camera_texts, const std::string& envelope_text,
    const std::string& start_text, std::string* error);

}  // namespace dockbench::layout
