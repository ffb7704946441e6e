#include "dockbench/workflow/study_request.h"

#include <cmath>

namespace dockbench::workflow {
namespace {

constexpr OptionScope kAll = ~0u;

// The checks both studies share: trials and threads in range.
template <class Options>
bool CheckTrialsAndThreads(const Options& o, const OptionTable<Options>& table,
                           bool by_keyword, std::string* error) {
  if (o.given.count("--trials") && (o.trials < 1 || o.trials > kMaxStudyTrials)) {
    *error = OptionName(table, "--trials", by_keyword) + ": must be in [1, 1e7]";
    return false;
  }
  if (o.threads < 0 || o.threads > kMaxStudyThreads) {
    *error = OptionName(table, "--threads", by_keyword) +
             ": must be in [0, 1024] (0: all cores)";
    return false;
  }
  return true;
}

// "--trials 5000000: <why>" when the override made the study too large.
template <class Options>
std::string SizeError(const Options& o, const OptionTable<Options>& table,
                      bool by_keyword, const std::string& why) {
  if (!o.given.count("--trials")) return why;
  return OptionName(table, "--trials", by_keyword) + " " + std::to_string(o.trials) +
         ": " + why;
}

}  // namespace

const OptionTable<GroundStudyOverrides>& GroundStudyOverrideTable() {
  using O = GroundStudyOverrides;
  static const OptionTable<O> table = {
      OverrideOption("--trials", "trials", "Override the study's trials per level",
                     &O::trials, kAll),
      OverrideOption("--seed", "seed", "Override the study's seed", &O::seed, kAll),
      OverrideOption("--noise-levels", "noise_levels_px",
                     "Override the study's pixel noise levels: SIGMA_PX,SIGMA_PX,...",
                     &O::noise_levels_px, kAll),
      FieldOption("--threads", "threads", "Worker threads (0: all cores)", &O::threads,
                  kAll),
  };
  return table;
}

bool GroundStudyOverrides::ApplyTo(groundtest::Study* study, bool by_keyword,
                                   std::string* error) const {
  const auto& table = GroundStudyOverrideTable();
  if (!CheckTrialsAndThreads(*this, table, by_keyword, error)) return false;
  if (given.count("--trials")) study->settings.trials = trials;
  if (given.count("--seed")) study->settings.seed = seed;
  if (given.count("--noise-levels")) {
    const std::string name = OptionName(table, "--noise-levels", by_keyword);
    if (noise_levels_px.empty()) {
      *error = name + ": give at least one level";
      return false;
    }
    for (double s : noise_levels_px)
      if (!(s >= 0.0 && std::isfinite(s))) {
        *error = name + ": levels must be >= 0 px";
        return false;
      }
    study->settings.noise_levels_px = noise_levels_px;
  }
  std::string why;
  if (!groundtest::CheckStudySize(*study, &why)) {
    *error = SizeError(*this, table, by_keyword, why);
    return false;
  }
  return true;
}

const OptionTable<LayoutCheckOverrides>& LayoutCheckOverrideTable() {
  using O = LayoutCheckOverrides;
  static const OptionTable<O> table = {
      OverrideOption("--trials", "trials", "Override the envelope's trials per cell",
                     &O::trials, kAll),
      OverrideOption("--seed", "seed", "Override the envelope's seed", &O::seed, kAll),
      FieldOption("--threads", "threads", "Worker threads (0: all cores)", &O::threads,
                  kAll),
  };
  return table;
}

bool LayoutCheckOverrides::ApplyTo(layout::Envelope* envelope, bool by_keyword,
                                   std::string* error) const {
  const auto& table = LayoutCheckOverrideTable();
  if (!CheckTrialsAndThreads(*this, table, by_keyword, error)) return false;
  if (given.count("--trials")) envelope->trials_per_cell = trials;
  if (given.count("--seed")) envelope->seed = seed;
  std::string why;
  if (!envelope->CheckSize(&why)) {
    *error = SizeError(*this, table, by_keyword, why);
    return false;
  }
  return true;
}

}  // namespace dockbench::workflow
