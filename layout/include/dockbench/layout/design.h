// `dockbench layout design`: searching the layouts a builder can make for the
// one that poses best over the approach envelope and meets the constraints.
//
// Every candidate is scored over the envelope's cells by the Cramer-Rao
// bound at each cell's nominal pose from the lights detected there (layout
// check's model), by its nearest relabeling (pose/symmetry.h) against the
// pixel noise at the farthest range, by the share of the final approach
// (cells where the placement's outer circle does not fit the image) with at
// least four lights detected, and by its objective with its worst light dead.
// The search: per number of lights, seeded random starts (darts thrown on
// the placement) each refined by Ceres on the bound and the constraints'
// penalties; the best few are then re-scored by layout check's Monte Carlo of
// the full solver, which ranks them. Each start and each finalist is a pure
// function of the problem and its index, so they may run anywhere (threads
// here, Dask through the Python module) with the same result.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "dockbench/layout/check.h"
#include "dockbench/layout/design_spec.h"
#include "dockbench/pose/layout.h"

namespace dockbench::layout {

struct DesignScore {
  int cruise_cells = 0;  // cells where the placement's outer circle fits the image
  // 95th percentile over the cruise cells of each cell's bound (RMS); a cell
  // with fewer than four lights detected, or no bound, counts as infinite.
  double rotation_p95_deg = std::numeric_limits<double>::infinity();
  double position_p95_mm = std::numeric_limits<double>::infinity();
  double objective = std::numeric_limits<double>::infinity();  // the spec's of the two
  // The nearest relabeling (colours counted only when they are a cue), and
  // that distance in pixel sigmas at the envelope's farthest distance.
  double symmetry_margin_mm = 0.0, symmetry_margin_sigma = 0.0;
  int final_cells = 0, final_covered = 0;  // covered: >= 4 lights detected
  double final_coverage = 1.0;             // covered / final cells; 1 without any
  // The worst objective with one light dead, and which light.
  double dead_light_objective = std::numeric_limits<double>::infinity();
  int dead_light_id = -1;
  double dead_light_ratio = std::numeric_limits<double>::infinity();
  double placement_violation_mm = 0.0;  // spacing and placement (0 when legal)
  bool feasible = false;
  std::vector<std::string> violations;  // one line per constraint missed
  // Layout check's Monte Carlo (finalists): the same percentiles of each
  // cell's RMS error of the full solver; trials 0 when not run.
  int monte_carlo_trials = 0;
  double mc_rotation_p95_deg = std::numeric_limits<double>::quiet_NaN();
  double mc_position_p95_mm = std::numeric_limits<double>::quiet_NaN();
  double mc_objective = std::numeric_limits<double>::quiet_NaN();
};

struct DesignCandidate {
  Layout layout;
  DesignScore score;
  int num_lights = 0;
  int start_index = -1;  // -1: the spec's start layout
  bool placed = false;   // false: the darts found no start (then no layout)
  int evaluations = 0;   // bound evaluations its refinement spent
};

// The bound-based score of a layout (no Monte Carlo).
DesignScore ScoreLayout(const DesignProblem& problem, const Layout& layout);

// One start: its darts, its refinement, its score. Pure in (problem,
// num_lights, start_index).
DesignCandidate RunDesignStart(const DesignProblem& problem, int num_lights,
                               int start_index);

// A finalist's Monte Carlo (layout check's, with the spec's finalist trials);
// pure in (problem, candidate).
DesignCandidate CheckFinalist(const DesignProblem& problem, DesignCandidate candidate,
                              int threads = 1);

// Feasible before infeasible, then the Monte-Carlo objective where both have
// one, then the bound's, then fewer lights, then the start's index.
bool RanksBefore(const DesignCandidate& a, const DesignCandidate& b);

// The (num_lights, start_index) of every start, in the order they are assembled.
std::vector<std::pair<int, int>> DesignStarts(const DesignProblem& problem);

struct DesignResult {
  std::vector<DesignCandidate> ranked;  // finalists first (by Monte Carlo), then the rest
  std::optional<DesignCandidate> start;  // the spec's start layout, scored the same way
  // Best per number of lights (the Pareto front of error against lights).
  std::vector<DesignCandidate> best_per_count;
  int starts = 0, evaluations = 0;
  const DesignCandidate* best() const { return ranked.empty() ? nullptr : &ranked[0]; }
};

struct DesignOptions {
  int threads = 0;  // 0: all cores
  std::function<void(const std::string& stage, int done, int total)> progress;
  // Where the work runs. Empty: this process's threads. Given (the Python
  // module's Dask client), each is handed all its tasks at once and returns
  // their candidates in the same order: RunDesignStart of each (num_lights,
  // start_index), CheckFinalist of each candidate. The result is the same.
  std::function<std::vector<DesignCandidate>(const std::vector<std::pair<int, int>>&)>
      run_starts;
  std::function<std::vector<DesignCandidate>(const std::vector<DesignCandidate>&)>
      check_finalists;
};

// The whole search: the starts, the finalists picked from them (and the
// spec's start layout) checked by the Monte Carlo, the result ranked.
DesignResult RunLayoutDesign(const DesignProblem& problem,
                             const DesignOptions& options = {});

}  // namespace dockbench::layout
