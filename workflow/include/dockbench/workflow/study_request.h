// The overrides of the two studies that read their settings from a file:
// the ground study (`dockbench groundtest`, Python's run_ground_study) and
// the layout check (`dockbench layout check|compare`, Python's
// check_layout and compare_layouts). One table each, as for pose
// (pose_request.h), so both front-ends take the same options under the
// same checks and messages.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "dockbench/groundtest/study.h"
#include "dockbench/layout/envelope.h"
#include "dockbench/workflow/option_table.h"

namespace dockbench::workflow {

constexpr int kMaxStudyTrials = 10000000;
constexpr int kMaxStudyThreads = 1024;

// Each field replaces the file's setting when given (`given`); threads is
// the run's own (0: all cores).
struct GroundStudyOverrides {
  int trials = 0;                       // trials per noise level, in [1, 1e7]
  std::uint64_t seed = 0;               // the study's seed
  std::vector<double> noise_levels_px;  // at least one, each >= 0
  int threads = 0;

  std::set<std::string> given;  // flags set through the table (ApplyOption)

  // Applies the given overrides to `study` and checks its size; false and
  // *error naming the option (its flag, or with by_keyword its keyword).
  bool ApplyTo(groundtest::Study* study, bool by_keyword, std::string* error) const;
};

const OptionTable<GroundStudyOverrides>& GroundStudyOverrideTable();

struct LayoutCheckOverrides {
  int trials = 0;          // trials per cell, in [1, 1e7]
  std::uint64_t seed = 0;  // the envelope's seed
  int threads = 0;

  std::set<std::string> given;

  bool ApplyTo(layout::Envelope* envelope, bool by_keyword, std::string* error) const;
};

const OptionTable<LayoutCheckOverrides>& LayoutCheckOverrideTable();

}  // namespace dockbench::workflow
