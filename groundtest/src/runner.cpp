#include "dockbench/groundtest/runner.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>

#include "dockbench/peer/opencv_pnp.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/synthetic.h"

namespace dockbench::groundtest {
namespace {

Vector6d PoseVector(const Rigid3d& pose) {
  const YawPitchRollDeg ypr = YawPitchRollFromRotation(pose.rotation);
  Vector6d v;
  v << ypr.yaw_deg, ypr.pitch_deg, ypr.roll_deg, pose.translation;
  return v;
}

std::optional<peer::OpenCvPnpMethod> OpenCvMethodOf(StudySolver solver) {
  switch (solver) {
    case StudySolver::kOpenCvIterative:
      return peer::OpenCvPnpMethod::kIterative;
    case StudySolver::kOpenCvEpnp:
      return peer::OpenCvPnpMethod::kEpnp;
    case StudySolver::kOpenCvSqpnp:
      return peer::OpenCvPnpMethod::kSqpnp;
    case StudySolver::kOpenCvIppe:
      return peer::OpenCvPnpMethod::kIppe;
    case StudySolver::kRpnp:
    case StudySolver::kRpnpRefine:
      break;
  }
  return std::nullopt;
}

TrialOutcome RunTrial(const Study& study, const GroundCase& c,
                      const std::vector<Eigen::Vector3d>& P, double sigma_px,
                      std::mt19937_64* rng) {
  const StudySettings& s = study.settings;
  const auto pixels = AddPixelNoise(c.pixels_px, sigma_px, rng);
  TrialOutcome t;
  std::optional<Rigid3d> pose;
  if (const std::optional<peer::OpenCvPnpMethod> method = OpenCvMethodOf(s.solver)) {
    const peer::OpenCvPnpResult r =
        peer::SolveOpenCvPnp(study.camera, P, pixels, *method, s.opencv_refine_lm);
    t.status = r.status;
    if (r.ok()) {
      pose = r.best().cam_from_station;
      const auto& cands = r.candidates;
      if (cands.size() > 1 && cands[0].rms_px > 0.0)
        t.ambiguous =
            (cands[1].rms_px * cands[1].rms_px) / (cands[0].rms_px * cands[0].rms_px) <
            s.ambiguity_cost_ratio;
    }
  } else {
    PoseEstimatorOptions options;
    // The study measures errors of every trial; it counts failures, not fits it deems
    // inconsistent.
    options.consistency_gate_sigmas = 0.0;
    options.refine = s.solver == StudySolver::kRpnpRefine;
    // At sigma 0 the covariance is scaled by the residuals' own estimate.
    options.pixel_sigma_px = sigma_px;
    const PoseEstimate e = EstimatePose(study.camera, P, pixels, options);
    t.status = e.status;
    if (e.ok()) {
      pose = e.best().cam_from_station;
      t.ambiguous =
          e.candidates.size() > 1 && e.second_to_best_cost_ratio < s.ambiguity_cost_ratio;
      if (e.covariance.valid && sigma_px > 0.0) {
        t.has_predicted_sigma = true;
        t.predicted_sigma << e.covariance.yaw_sigma_deg, e.covariance.pitch_sigma_deg,
            e.covariance.roll_sigma_deg, e.covariance.position_sigma_mm;
      }
    }
  }
  if (!pose || !pose->AllFinite()) return t;
  t.ok = true;
  t.rotation = pose->rotation;
  t.estimate = PoseVector(*pose);
  const Vector6d truth = PoseVector(c.truth_cam_from_station);
  for (int a = 0; a < 3; ++a) t.error[a] = AngleDifferenceDeg(t.estimate[a], truth[a]);
  for (int a = 3; a < 6; ++a) t.error[a] = t.estimate[a] - truth[a];
  t.rotation_error_deg =
      RotationDistanceRad(pose->rotation, c.truth_cam_from_station.rotation) * 180.0 /
      M_PI;
  t.position_error_mm = (pose->translation - c.truth_cam_from_station.translation).norm();
  return t;
}

CaseLevelResult SummarizeCase(const GroundCase& c, double sigma_px,
                              const std::vector<TrialOutcome>& trials) {
  CaseLevelResult r;
  r.case_id = c.id;
  r.sigma_px = sigma_px;
  r.truth = PoseVector(c.truth_cam_from_station);
  r.trials = static_cast<int>(trials.size());
  std::vector<std::vector<double>> abs_axis(6);
  std::vector<double> rot, pos, rel;
  Vector6d sum_sq = Vector6d::Zero(), pred = Vector6d::Zero();
  Vector6d err_sum = Vector6d::Zero();
  Eigen::Matrix3d rot_sum = Eigen::Matrix3d::Zero();
  int ok = 0, with_pred = 0;
  for (const auto& t : trials) {
    if (!t.ok) {
      ++r.failures;
      continue;
    }
    ++ok;
    r.ambiguous += t.ambiguous;
    // Angles are averaged through their errors so a wrap at +-180 cannot bias the mean.
    err_sum += t.error;
    sum_sq += t.error.cwiseProduct(t.error);
    for (int a = 0; a < 6; ++a) abs_axis[a].push_back(std::abs(t.error[a]));
    rot.push_back(t.rotation_error_deg);
    pos.push_back(t.position_error_mm);
    rel.push_back(100.0 * t.position_error_mm /
                  c.truth_cam_from_station.translation.norm());
    rot_sum += t.rotation;
    if (t.has_predicted_sigma) {
      pred += t.predicted_sigma;
      ++with_pred;
    }
  }
  for (int a = 0; a < 6; ++a) r.abs_axis_error.push_back(Summarize(abs_axis[a]));
  r.rotation_error_deg = Summarize(rot);
  r.position_error_mm = Summarize(pos);
  r.relative_position_error_percent = Summarize(rel);
  if (ok > 0) {
    const Vector6d mean_err = err_sum / ok;
    r.mean_estimate = r.truth + mean_err;
    for (int a = 0; a < 3; ++a)
      r.mean_estimate[a] = AngleDifferenceDeg(r.mean_estimate[a], 0.0);
    r.paper_abs_error = mean_err.cwiseAbs();
    r.observed_std =
        (sum_sq / ok - mean_err.cwiseProduct(mean_err)).cwiseMax(0.0).cwiseSqrt() *
        (ok > 1 ? std::sqrt(ok / (ok - 1.0)) : 1.0);
    r.mean_rotation = NearestRotation(rot_sum);
  } else {
    r.mean_estimate.setConstant(std::nan(""));
    r.paper_abs_error.setConstant(std::nan(""));
    r.observed_std.setConstant(std::nan(""));
  }
  if (with_pred > 0) {
    r.has_predicted_sigma = true;
    r.predicted_sigma_mean = pred / with_pred;
  }
  return r;
}

}  // namespace

std::uint64_t TrialSeed(std::uint64_t seed, int level, int case_index, int trial) {
  return DeriveSeed(seed, static_cast<std::uint64_t>(level),
                    static_cast<std::uint64_t>(case_index),
                    static_cast<std::uint64_t>(trial));
}

GroundStudyResult RunGroundStudy(const Study& study, const GroundRunOptions& options) {
  const auto& s = study.settings;
  const int num_levels = static_cast<int>(s.noise_levels_px.size());
  const int num_cases = static_cast<int>(study.cases.size());
  GroundStudyResult result;
  if (options.keep_trials)
    result.trials.assign(num_levels, std::vector<std::vector<TrialOutcome>>(num_cases));
  std::vector<std::vector<Eigen::Vector3d>> points(num_cases);
  for (int c = 0; c < num_cases; ++c)
    for (int id : study.cases[c].landmark_ids)
      points[c].push_back(
          study.layout.landmarks[study.layout.IndexOf(id)].position_in_station_mm);

  // Tasks (level, case) run in windows: a window is solved in parallel, then
  // summarised and handed to the sink in task order, and its trials are
  // dropped. Memory holds one window's trials, not the study's, and every
  // number is independent of the thread count.
  const int total = num_levels * num_cases;
  const int window =
      std::max(1, std::min(total, static_cast<int>(std::max(1L, options.window_trials) /
                                                   std::max(1, s.trials))));
  std::vector<std::vector<TrialOutcome>> trials(window);
  tbb::task_arena arena(options.threads > 0 ? options.threads
                                            : tbb::task_arena::automatic);
  std::vector<std::vector<double>> rot(num_levels), pos(num_levels);
  result.levels.resize(num_levels);
  for (int begin = 0; begin < total && !result.stopped; begin += window) {
    const int end = std::min(total, begin + window);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(begin, end, 1),
                        [&](const tbb::blocked_range<int>& range) {
                          for (int task = range.begin(); task != range.end(); ++task) {
                            const int level = task / num_cases, c = task % num_cases;
                            auto& out = trials[task - begin];
                            out.resize(s.trials);
                            for (int k = 0; k < s.trials; ++k) {
                              std::mt19937_64 rng(TrialSeed(s.seed, level, c, k));
                              out[k] = RunTrial(study, study.cases[c], points[c],
                                                s.noise_levels_px[level], &rng);
                            }
                          }
                        });
    });
    for (int task = begin; task < end; ++task) {
      const int level = task / num_cases, c = task % num_cases;
      auto& out = trials[task - begin];
      LevelResult& L = result.levels[level];
      L.cases.push_back(SummarizeCase(study.cases[c], s.noise_levels_px[level], out));
      for (const auto& t : out)
        if (t.ok) {
          rot[level].push_back(t.rotation_error_deg);
          pos[level].push_back(t.position_error_mm);
        }
      if (options.trials && !options.trials(level, c, out)) result.stopped = true;
      if (options.keep_trials) result.trials[level][c] = std::move(out);
      out = {};
      if (options.progress) options.progress(task + 1, total);
      if (result.stopped) break;
    }
  }
  if (result.stopped) return result;

  // Aggregation runs in a fixed order, so the numbers do not depend on threads.
  for (int level = 0; level < num_levels; ++level) {
    LevelResult& L = result.levels[level];
    L.sigma_px = s.noise_levels_px[level];
    std::vector<Vector6d> truths, means;
    std::vector<Eigen::Matrix3d> R_truth, R_mean;
    for (int c = 0; c < num_cases; ++c) {
      const CaseLevelResult& r = L.cases[c];
      L.failures += r.failures;
      L.ambiguous += r.ambiguous;
      L.trials += r.trials;
      if (r.failures < r.trials) {
        truths.push_back(r.truth);
        means.push_back(r.mean_estimate);
        R_truth.push_back(study.cases[c].truth_cam_from_station.rotation);
        R_mean.push_back(r.mean_rotation);
      }
    }
    L.paper = ComputePaperMetric(truths, means);
    L.rotation_error_deg = Summarize(rot[level]);
    L.position_error_mm = Summarize(std::move(pos[level]));
    L.pooled_rotation_error_deg = std::move(rot[level]);
    L.boresight = EstimateBoresight(R_truth, R_mean);
    if (L.boresight.valid) {
      std::vector<Vector6d> corrected = means;
      for (std::size_t i = 0; i < corrected.size(); ++i) {
        const YawPitchRollDeg ypr =
            YawPitchRollFromRotation(L.boresight.rotation.transpose() * R_mean[i]);
        corrected[i][0] = ypr.yaw_deg;
        corrected[i][1] = ypr.pitch_deg;
        corrected[i][2] = ypr.roll_deg;
      }
      L.paper_without_boresight = ComputePaperMetric(truths, corrected);
    }
  }
  return result;
}

}  // namespace dockbench::groundtest
