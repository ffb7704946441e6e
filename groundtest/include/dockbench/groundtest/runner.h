// Runs a ground study: for every noise level, case and trial, Gaussian noise
// on the labeled pixels, a pose, and its errors against the ground truth.
// Parallel over (level, case); every trial draws from its own generator
// seeded by (seed, level, case, trial), so results are identical for any
// thread count.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dockbench/groundtest/metrics.h"
#include "dockbench/groundtest/study.h"
#include "dockbench/pose/status.h"

namespace dockbench::groundtest {

struct TrialOutcome {
  bool ok = false;
  PoseStatus status = PoseStatus::kNoSolution;
  Vector6d estimate = Vector6d::Zero();  // yaw, pitch, roll (deg), x, y, z (mm)
  Vector6d error = Vector6d::Zero();     // estimate - truth, angles wrapped
  double rotation_error_deg = 0.0;       // geodesic
  double position_error_mm = 0.0;        // norm
  bool ambiguous = false;
  bool has_predicted_sigma = false;
  Vector6d predicted_sigma = Vector6d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // R_cam_station estimate
};

struct CaseLevelResult {
  std::string case_id;
  double sigma_px = 0.0;
  Vector6d truth = Vector6d::Zero();
  int trials = 0, failures = 0, ambiguous = 0;
  Vector6d mean_estimate = Vector6d::Zero();    // over successful trials
  Vector6d paper_abs_error = Vector6d::Zero();  // |mean - truth|
  std::vector<Distribution> abs_axis_error;     // 6 axes
  Distribution rotation_error_deg, position_error_mm, relative_position_error_percent;
  Vector6d observed_std = Vector6d::Zero();
  bool has_predicted_sigma = false;
  Vector6d predicted_sigma_mean = Vector6d::Zero();
  Eigen::Matrix3d mean_rotation = Eigen::Matrix3d::Identity();  // chordal mean of trials
};

struct LevelResult {
  double sigma_px = 0.0;
  std::vector<CaseLevelResult> cases;
  PaperMetric paper;
  Distribution rotation_error_deg, position_error_mm;  // pooled over cases
  int failures = 0, ambiguous = 0, trials = 0;
  Boresight boresight;
  PaperMetric paper_without_boresight;  // orientation after removing the boresight
  std::vector<double>
      pooled_rotation_error_deg;  // every successful trial's, in (case, trial) order
};

struct GroundStudyResult {
  std::vector<LevelResult> levels;
  // [level][case][trial], only with GroundRunOptions::keep_trials.
  std::vector<std::vector<std::vector<TrialOutcome>>> trials;
  bool stopped =
      false;  // the trials sink asked to stop (e.g. a full disk): levels are incomplete
};

// Trials solved before they are summarised and handed on: the memory a
// study needs besides 16 bytes per trial (the pooled errors, for exact
// medians) and one summary per (case, level).
constexpr long kGroundTrialsPerWindow = 200000;

struct GroundRunOptions {
  int threads = 0;  // 0: all cores
  // Called in task order, (level, case) by (level, case), on the calling thread.
  std::function<void(int done, int total)> progress;
  // Each (level, case)'s trials, in order, as they are solved: a report
  // streams them to disk. Returning false stops the study.
  std::function<bool(int level, int case_index, const std::vector<TrialOutcome>& trials)>
      trials;
  // Also keep every trial in GroundStudyResult::trials (memory grows with the study).
  bool keep_trials = false;
  // Trials solved per window (kGroundTrialsPerWindow); results do not depend on it.
  long window_trials = kGroundTrialsPerWindow;
};

GroundStudyResult RunGroundStudy(const Study& study,
                                 const GroundRunOptions& options = {});

// The per-trial seed: SplitMix64 of the study seed mixed with the indices.
std::uint64_t TrialSeed(std::uint64_t seed, int level, int case_index, int trial);

}  // namespace dockbench::groundtest
