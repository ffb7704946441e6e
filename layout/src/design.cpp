#include "dockbench/layout/design.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numeric>

#include "design_cells.h"
#include "stats.h"

namespace dockbench::layout {
namespace {

// Lower is better; NaN (not run) and infinity last.
bool Less(double a, double b) {
  const bool fa = std::isfinite(a), fb = std::isfinite(b);
  if (fa != fb) return fa;
  return fa && a < b;
}

}  // namespace

bool RanksBefore(const DesignCandidate& a, const DesignCandidate& b) {
  if (a.placed != b.placed) return a.placed;
  if (a.score.feasible != b.score.feasible) return a.score.feasible;
  const bool ma = a.score.monte_carlo_trials > 0, mb = b.score.monte_carlo_trials > 0;
  if (ma && mb && a.score.mc_objective != b.score.mc_objective)
    return Less(a.score.mc_objective, b.score.mc_objective);
  if (a.score.objective != b.score.objective)
    return Less(a.score.objective, b.score.objective);
  if (a.num_lights != b.num_lights) return a.num_lights < b.num_lights;
  return a.start_index < b.start_index;
}

std::vector<std::pair<int, int>> DesignStarts(const DesignProblem& problem) {
  std::vector<std::pair<int, int>> starts;
  for (int n = problem.spec.min_lights; n <= problem.spec.max_lights; ++n)
    for (int k = 0; k < problem.spec.starts; ++k) starts.emplace_back(n, k);
  return starts;
}

namespace {

// From the starts' candidates, the indices of the finalists, best first.
std::vector<int> PickFinalists(const DesignProblem& problem,
                               const std::vector<DesignCandidate>& starts) {
  std::vector<int> order(starts.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return RanksBefore(starts[a], starts[b]); });
  std::vector<int> picked;
  for (int i : order)
    if (starts[i].placed && static_cast<int>(picked.size()) < problem.spec.finalists)
      picked.push_back(i);
  return picked;
}

// The spec's start layout as a candidate (index -1), scored by the bound.
DesignCandidate StartCandidate(const DesignProblem& problem) {
  DesignCandidate c;
  if (!problem.start) return c;
  c.layout = *problem.start;
  c.num_lights = static_cast<int>(c.layout.landmarks.size());
  c.placed = true;
  c.score = ScoreLayout(problem, c.layout);
  return c;
}

DesignResult AssembleDesign(std::vector<DesignCandidate> starts,
                            const std::vector<int>& finalist_indices,
                            std::vector<DesignCandidate> checked_finalists,
                            std::optional<DesignCandidate> checked_start) {
  DesignResult result;
  result.starts = static_cast<int>(starts.size());
  for (const auto& c : starts) result.evaluations += c.evaluations;
  std::vector<bool> is_finalist(starts.size(), false);
  for (int i : finalist_indices) is_finalist[i] = true;
  std::sort(checked_finalists.begin(), checked_finalists.end(), RanksBefore);
  result.ranked = std::move(checked_finalists);
  std::vector<DesignCandidate> rest;
  for (std::size_t i = 0; i < starts.size(); ++i)
    if (!is_finalist[i]) rest.push_back(std::move(starts[i]));
  std::sort(rest.begin(), rest.end(), RanksBefore);
  for (auto& c : rest) result.ranked.push_back(std::move(c));
  std::map<int, bool> seen;
  for (const auto& c : result.ranked)
    if (c.placed && !seen[c.num_lights]) {
      seen[c.num_lights] = true;
      result.best_per_count.push_back(c);
    }
  std::sort(result.best_per_count.begin(), result.best_per_count.end(),
            [](const DesignCandidate& a, const DesignCandidate& b) {
              return a.num_lights < b.num_lights;
            });
  result.start = std::move(checked_start);
  return result;
}

}  // namespace

DesignCandidate CheckFinalist(const DesignProblem& problem, DesignCandidate candidate,
                              int threads) {
  if (!candidate.placed) return candidate;
  Envelope e = problem.envelope;
  if (problem.spec.finalist_trials > 0) e.trials_per_cell = problem.spec.finalist_trials;
  LayoutCheckOptions options;
  options.threads = threads;
  DesignScore& s = candidate.score;
  s.monte_carlo_trials = e.trials_per_cell;
  s.mc_rotation_p95_deg = s.mc_position_p95_mm = -1.0;
  const double inf = std::numeric_limits<double>::infinity();
  // The worst camera's percentiles.
  for (std::size_t k = 0; k < problem.cameras.size(); ++k) {
    const LayoutCheckResult check =
        RunLayoutCheck(candidate.layout, problem.cameras[k], e, options);
    const internal::DesignCells cells(problem, static_cast<int>(k));
    std::vector<double> rot, pos;
    for (int c = 0; c < cells.size(); ++c) {
      if (!cells.counts(c)) continue;
      const CellResult& r = check.cells[c];
      rot.push_back(r.solved > 0 ? r.rotation_rms_deg : inf);
      pos.push_back(r.solved > 0 ? r.position_rms_mm : inf);
    }
    s.mc_rotation_p95_deg =
        std::max(s.mc_rotation_p95_deg, internal::Quantile(rot, 0.95));
    s.mc_position_p95_mm = std::max(s.mc_position_p95_mm, internal::Quantile(pos, 0.95));
  }
  s.mc_objective = problem.spec.objective == DesignObjective::kRotationP95
                       ? s.mc_rotation_p95_deg
                       : s.mc_position_p95_mm;
  return candidate;
}

DesignResult RunLayoutDesign(const DesignProblem& problem, const DesignOptions& options) {
  const std::vector<std::pair<int, int>> tasks = DesignStarts(problem);
  std::vector<DesignCandidate> starts;
  if (options.run_starts) {
    starts = options.run_starts(tasks);
  } else {
    starts.resize(tasks.size());
    std::mutex progress_mutex;
    int done = 0;
    const int total = static_cast<int>(tasks.size());
    tbb::task_arena arena(options.threads > 0 ? options.threads
                                              : tbb::task_arena::automatic);
    arena.execute([&] {
      tbb::parallel_for(0, total, [&](int i) {
        starts[i] = RunDesignStart(problem, tasks[i].first, tasks[i].second);
        if (options.progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          options.progress("starts", ++done, total);
        }
      });
    });
  }
  const std::vector<int> finalists = PickFinalists(problem, starts);
  std::vector<DesignCandidate> to_check;
  for (int i : finalists) to_check.push_back(starts[i]);
  if (problem.start) to_check.push_back(StartCandidate(problem));
  std::vector<DesignCandidate> checked;
  if (options.check_finalists) {
    checked = options.check_finalists(to_check);
  } else {
    for (std::size_t k = 0; k < to_check.size(); ++k) {
      checked.push_back(CheckFinalist(problem, to_check[k], options.threads));
      if (options.progress)
        options.progress("finalists", static_cast<int>(k) + 1,
                         static_cast<int>(to_check.size()));
    }
  }
  std::optional<DesignCandidate> start;
  if (problem.start) {
    start = std::move(checked.back());
    checked.pop_back();
  }
  return AssembleDesign(std::move(starts), finalists, std::move(checked),
                        std::move(start));
}

}  // namespace dockbench::layout
