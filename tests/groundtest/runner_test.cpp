#include "dockbench/groundtest/runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "dockbench/groundtest/report.h"
#include "dockbench/pose/synthetic.h"

namespace dockbench::groundtest {
namespace {

namespace fs = std::filesystem;
const std::string kStudy =
    std::string(DOCKBENCH_FIXTURES_DIR) + "/groundtest/paper_cases.yaml";

Study LoadFixture(int trials) {
  std::string error;
  auto s = ReadStudyFile(kStudy, &error);
  EXPECT_TRUE(s) << error;
  s->settings.trials = trials;
  return *s;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(GroundStudy, ExactPixelsAtZeroNoiseGiveTheTruth) {
  Study s = LoadFixture(3);
  s.settings.noise_levels_px = {0.0};
  // Replace the fixture's labeled pixels with exact projections.
  for (auto& c : s.cases) {
    std::vector<Eigen::Vector3d> P;
    for (int id : c.landmark_ids)
      P.push_back(s.layout.landmarks[s.layout.IndexOf(id)].position_in_station_mm);
    c.pixels_px = *ProjectPoints(s.camera, P, c.truth_cam_from_station);
  }
  const GroundStudyResult r = RunGroundStudy(s);
  ASSERT_EQ(r.levels.size(), 1u);
  for (const auto& c : r.levels[0].cases) {
    EXPECT_EQ(c.failures, 0);
    EXPECT_LT((c.mean_estimate - c.truth).cwiseAbs().maxCoeff(), 1e-6) << c.case_id;
    EXPECT_LT(c.rotation_error_deg.max, 1e-6);
  }
  EXPECT_LT(r.levels[0].paper.orientation_deg, 1e-6);
  EXPECT_LT(r.levels[0].paper.position_mm, 1e-6);
}

TEST(GroundStudy, StatisticsFollowTheNoise) {
  const GroundStudyResult r = RunGroundStudy(LoadFixture(200));
  ASSERT_EQ(r.levels.size(), 3u);
  // Per-trial error grows with sigma, and the predicted sigma is honest
  // (within 25 % of the observed spread for every axis of cases that are not
  // near the planar ambiguity).
  EXPECT_LT(r.levels[0].rotation_error_deg.median, r.levels[1].rotation_error_deg.median);
  EXPECT_LT(r.levels[1].rotation_error_deg.median, r.levels[2].rotation_error_deg.median);
  for (const auto& c : r.levels[1].cases) {
    EXPECT_EQ(c.failures, 0);
    EXPECT_EQ(c.trials, 200);
    ASSERT_TRUE(c.has_predicted_sigma);
    if (c.ambiguous > 0) continue;
    for (int a = 3; a < 6; ++a)
      EXPECT_NEAR(c.predicted_sigma_mean[a] / c.observed_std[a], 1.0, 0.25)
          << "case " << c.case_id << " axis " << a;
  }
}

TEST(GroundStudy, RecoversAnInjectedBoresight) {
  Study s = LoadFixture(20);
  s.settings.noise_levels_px = {0.5};
  // The compass is mounted 2 degrees off: every ground truth is rotated by B^-1.
  const Eigen::Matrix3d B = RotationFromAngleAxis(Eigen::Vector3d(0.02, -0.025, 0.01));
  for (auto& c : s.cases) {
    std::vector<Eigen::Vector3d> P;
    for (int id : c.landmark_ids)
      P.push_back(s.layout.landmarks[s.layout.IndexOf(id)].position_in_station_mm);
    c.pixels_px = *ProjectPoints(s.camera, P, c.truth_cam_from_station);
    c.truth_cam_from_station.rotation = B.transpose() * c.truth_cam_from_station.rotation;
  }
  const GroundStudyResult r = RunGroundStudy(s);
  const Boresight& b = r.levels[0].boresight;
  ASSERT_TRUE(b.valid);
  EXPECT_LT(RotationDistanceRad(b.rotation, B) * 180 / M_PI, 0.3);
  EXPECT_LT(r.levels[0].paper_without_boresight.orientation_deg,
            0.5 * r.levels[0].paper.orientation_deg);
}

TEST(GroundStudy, ReportIsByteIdenticalForAnyThreadCount) {
  const Study s = LoadFixture(50);
  const fs::path base = fs::temp_directory_path() / "dockbench_gt_threads";
  fs::remove_all(base);
  std::vector<std::string> notes;
  std::string error;
  ReportOptions report;
  report.plots = false;
  {
    // One thread, every trial kept in memory, the report written after.
    GroundRunOptions options;
    options.threads = 1;
    options.keep_trials = true;
    const GroundStudyResult r = RunGroundStudy(s, options);
    ASSERT_TRUE(
        WriteGroundStudyReport(s, r, (base / "1").string(), report, &notes, &error))
        << error;
  }
  {
    // Two threads, trials streamed to disk in windows of three (level, case) tasks.
    GroundRunOptions options;
    options.threads = 2;
    options.window_trials = 3 * 50;
    fs::create_directories(base / "2");
    ASSERT_TRUE(
        RunGroundStudyReport(s, options, (base / "2").string(), report, &notes, &error))
        << error;
  }
  for (const char* f :
       {"report.md", "summary.json", "summary.csv", "trials.csv", "table.tex"}) {
    const std::string a = Slurp(base / "1" / f), b = Slurp(base / "2" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, b) << f;
  }
  // A different seed changes the trials.
  Study other = s;
  other.settings.seed += 1;
  fs::create_directories(base / "other");
  ASSERT_TRUE(
      RunGroundStudyReport(other, {}, (base / "other").string(), report, &notes, &error));
  EXPECT_NE(Slurp(base / "1" / "trials.csv"), Slurp(base / "other" / "trials.csv"));
  fs::remove_all(base);
}

TEST(GroundStudy, FailedReportLeavesNothingBehind) {
  const Study s = LoadFixture(2);
  GroundRunOptions keep;
  keep.keep_trials = true;
  const GroundStudyResult r = RunGroundStudy(s, keep);
  std::vector<std::string> notes;
  std::string error;
  ReportOptions report;
  report.plots = true;
  report.gnuplot = "/bin/false";  // exists, and fails
  const fs::path out = fs::temp_directory_path() / "dockbench_gt_fail";
  fs::remove_all(out);
  EXPECT_FALSE(WriteGroundStudyReport(s, r, out.string(), report, &notes, &error));
  EXPECT_NE(error.find("gnuplot failed"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(fs::temp_directory_path()))
    EXPECT_EQ(entry.path().filename().string().rfind(".dockbench-", 0), std::string::npos)
        << entry.path();
}

TEST(GroundStudy, TrialSeedsAreDistinct) {
  EXPECT_NE(TrialSeed(1, 0, 0, 0), TrialSeed(1, 0, 0, 1));
  EXPECT_NE(TrialSeed(1, 0, 1, 0), TrialSeed(1, 1, 0, 0));
  EXPECT_EQ(TrialSeed(7, 2, 3, 4), TrialSeed(7, 2, 3, 4));
}

}  // namespace
}  // namespace dockbench::groundtest
