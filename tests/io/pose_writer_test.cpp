// The pose writers (pose_writer.h): what each solver's result prints, on
// exact synthetic pixels.
#include "dockbench/io/pose_writer.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "dockbench/peer/opencv_pnp.h"
#include "dockbench/pose/euler.h"
#include "test_util.h"

namespace dockbench::io {
namespace {

std::size_t CsvFields(const std::string& line) {
  return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
}

struct Scene {
  CameraModel camera = testing::TestCamera();
  Layout layout = MakePaperStationLayout();
  Rigid3d truth = MakeCamFromStation({12, -8, 30}, {200, -120, 5000});
  std::vector<Eigen::Vector2d> pixels = *ProjectPoints(camera, layout.Positions(), truth);
  std::vector<int> ids() const {
    std::vector<int> out;
    for (const auto& l : layout.landmarks) out.push_back(l.id);
    return out;
  }
};

TEST(PoseWriter, ARefinedPosePrintsItsPoseResidualsSigmasAndTermination) {
  const Scene s;
  PoseEstimatorOptions o;
  o.pixel_sigma_px = 0.5;
  const PoseEstimate e = EstimatePose(s.camera, s.layout.Positions(), s.pixels, o);
  ASSERT_TRUE(e.ok()) << e.message;
  const PoseRecord r = PoseRecordFromEstimate("f1", s.ids(), "dockbench-rpnp+refine", e);
  const nlohmann::json j = PoseRecordJson(r, true);
  EXPECT_EQ(j["frame"], "f1");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["num_points"], 8);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(j["pose"]["t_cam_station_mm"][k].get<double>(), s.truth.translation[k],
                1e-6);  // exact pixels
  const YawPitchRollDeg ypr = YawPitchRollFromRotation(s.truth.rotation);
  EXPECT_NEAR(j["pose"]["yaw_pitch_roll_deg"][0].get<double>(), ypr.yaw_deg, 1e-6);
  EXPECT_EQ(j["residuals_px"].size(), 8u);
  EXPECT_TRUE(j["residuals_px"].contains(std::to_string(s.ids()[3])));
  EXPECT_EQ(j["sigma"]["pixel_sigma_px"], 0.5);
  EXPECT_EQ(j["covariance"]["matrix"].size(), 6u);
  EXPECT_EQ(j["termination"], e.best().termination_message);
  EXPECT_TRUE(j.contains("cost"));
  EXPECT_EQ(j["candidates"].size(), e.candidates.size());
  const std::string header = PoseCsvHeader();
  const std::string row = PoseCsvRow(r);
  EXPECT_EQ(CsvFields(row), CsvFields(header.substr(0, header.size() - 1)));
  EXPECT_EQ(row.rfind("f1,ok,dockbench-rpnp+refine,8,", 0), 0u) << row;
}

TEST(PoseWriter, AnOpenCvPoseHasNoCostAndAFailureOnlyItsStatus) {
  const Scene s;
  const PoseRecord cv = peer::PoseRecordFromOpenCv(
      "f2", s.ids(), "opencv-ippe",
      peer::SolveOpenCvPnp(s.camera, s.layout.Positions(), s.pixels,
                           peer::OpenCvPnpMethod::kIppe, true));
  ASSERT_TRUE(cv.ok);
  const nlohmann::json j = PoseRecordJson(cv, true);
  EXPECT_FALSE(j.contains("cost"));
  EXPECT_FALSE(j.contains("sigma"));
  EXPECT_FALSE(j.contains("termination"));
  for (const auto& c : j["candidates"]) EXPECT_FALSE(c.contains("cost"));
  // IPPE's pair: the second without a cost ratio (null, not NaN).
  ASSERT_TRUE(j.contains("ambiguity"));
  EXPECT_TRUE(j["ambiguity"]["second_to_best_cost_ratio"].is_null());

  PoseEstimate failed;
  failed.status = PoseStatus::kTooFewPoints;
  failed.message = "3 points, need at least 4";
  const PoseRecord r = PoseRecordFromEstimate("f3", {1, 2, 3}, "dockbench-rpnp", failed);
  const nlohmann::json f = PoseRecordJson(r, true);
  EXPECT_EQ(f.size(), 5u) << f.dump();  // frame, status, solver, num_points, message
  EXPECT_EQ(f["message"], "3 points, need at least 4");
  const std::string row = PoseCsvRow(r);
  EXPECT_EQ(row, "f3," + r.status +
                     ",dockbench-rpnp,3,,,,,,,,,,,,,,,\"3 points, need at least 4\"");
}

TEST(PoseWriter, NonFiniteNumbersAreNullOrEmptyNeverNan) {
  const Scene s;
  PoseEstimate e = EstimatePose(s.camera, s.layout.Positions(), s.pixels);
  ASSERT_TRUE(e.ok());
  PoseRecord r = PoseRecordFromEstimate("a,b", s.ids(), "dockbench", e);
  r.candidates[0].rms_px = std::numeric_limits<double>::quiet_NaN();
  r.second_to_best_cost_ratio = std::numeric_limits<double>::infinity();
  const std::string json = PoseRecordJson(r, false).dump();
  EXPECT_EQ(json.find("nan"), std::string::npos);
  EXPECT_EQ(json.find("inf"), std::string::npos);
  EXPECT_TRUE(PoseRecordJson(r, false)["rms_px"].is_null());
  const std::string row = PoseCsvRow(r);
  EXPECT_EQ(row.find("nan"), std::string::npos);
  EXPECT_EQ(row.find("inf"), std::string::npos);
  EXPECT_EQ(row.rfind("\"a,b\",", 0), 0u);  // a frame name with a comma is quoted
  EXPECT_EQ(CsvQuote("say \"hi\""), "\"say \"\"hi\"\"\"");
}

}  // namespace
}  // namespace dockbench::io
