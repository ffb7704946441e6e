#include "dockbench/groundtest/study.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "dockbench/pose/euler.h"

namespace dockbench::groundtest {
namespace {

namespace fs = std::filesystem;
const std::string kFixtures = DOCKBENCH_FIXTURES_DIR;

class StudyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("dockbench_study_" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  // A valid study with one case, edited by `edit`.
  std::string Write(const std::string& cases, const std::string& extra = "") {
    const std::string path = (dir / "study.yaml").string();
    std::ofstream(path) << "camera: " << kFixtures
                        << "/cameras/ground_study_1280x960_f700.yaml\n"
                        << "layout: " << kFixtures << "/layouts/paper_ring8.yaml\n"
                        << extra << "cases:\n"
                        << cases;
    return path;
  }
  static std::string Pixels(const std::string& replace_7 = "7: [740.1, 383.5]") {
    return "    pixels: {0: [772.6, 464.6], 1: [740.1, 544.2], 2: [659.7, 577.7], 3: "
           "[579.4, 547.3], "
           "4: [545.3, 467.4], 5: [576.4, 385.8], 6: [657.7, 350.8], " +
           replace_7 + "}\n";
  }
  static std::string Truth() {
    return "    ground_truth: {yaw_pitch_roll_deg: [0, 4.5, -0.8], position_mm: [99.2, "
           "-73.6, 3686.5]}\n";
  }
  fs::path dir;
};

TEST_F(StudyTest, BundledFixtureLoads) {
  std::string error;
  const auto s = ReadStudyFile(kFixtures + "/groundtest/paper_cases.yaml", &error);
  ASSERT_TRUE(s) << error;
  EXPECT_EQ(s->cases.size(), 8u);
  EXPECT_EQ(s->settings.trials, 1000);
  EXPECT_EQ(s->settings.noise_levels_px, (std::vector<double>{0, 3, 5}));
  EXPECT_EQ(s->cases[3].id, "d");
  const YawPitchRollDeg ypr =
      YawPitchRollFromRotation(s->cases[3].truth_cam_from_station.rotation);
  EXPECT_NEAR(ypr.yaw_deg, 18.9, 1e-9);
  EXPECT_NEAR(s->cases[3].truth_cam_from_station.translation.x(), -1212.8, 1e-9);
}

TEST_F(StudyTest, InstrumentGroundTruth) {
  const std::string gt =
      "    ground_truth:\n      compass: {convention: ned-zyx, mounting: optical,\n"
      "                camera: {heading_deg: 0, pitch_deg: 0, roll_deg: 0},\n"
      "                station: {heading_deg: 30, pitch_deg: 0, roll_deg: 0}}\n"
      "      geodetic: {camera: {latitude_deg: 38.89996, longitude_deg: 121.6, height_m: "
      "0},\n"
      "                 station: {latitude_deg: 38.9, longitude_deg: 121.6, height_m: "
      "0}}\n";
  std::string error;
  const auto s = ReadStudyFile(Write("  - id: a\n" + Pixels() + gt), &error);
  ASSERT_TRUE(s) << error;
  EXPECT_EQ(s->cases[0].orientation_source, "compass");
  EXPECT_EQ(s->cases[0].position_source, "geodetic");
  EXPECT_NEAR(
      YawPitchRollFromRotation(s->cases[0].truth_cam_from_station.rotation).yaw_deg, 30,
      1e-9);
  EXPECT_NEAR(s->cases[0].truth_cam_from_station.translation.z(), 4440.0,
              10.0);  // 0.00004 deg of latitude
}

TEST_F(StudyTest, BadStudiesNameFileCaseAndField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "cases: missing"},
      {"  3\n", "cases: expected a list"},
      {"  []\n", "the study has no cases"},
      {"  - id: a\n" + Pixels("") + Truth(), "case 'a'.pixels: missing landmarks 7"},
      {"  - id: a\n" + Pixels("7: [740.1, 383.5], 9: [1, 1]") + Truth(),
       "case 'a'.pixels.9: landmark id 9 is not in the layout"},
      {"  - id: a\n" + Pixels("7: [1740.1, 383.5]") + Truth(),
       "case 'a'.pixels.7: pixel (1740.1"},
      {"  - id: a\n" + Pixels("7: [.nan, 383.5]") + Truth(),
       "case 'a'.pixels.7[0]: must be finite"},
      {"  - id: a\n" + Pixels(), "case 'a'.ground_truth: missing"},
      {"  - id: a\n" + Pixels() + "    ground_truth: {position_mm: [0, 0, 1000]}\n",
       "needs yaw_pitch_roll_deg or compass"},
      {"  - id: a\n" + Pixels() +
           "    ground_truth: {position_mm: [0, 0, 1000], compass: {convention: enu, "
           "camera: {}, station: {}}}\n",
       "case 'a'.ground_truth.compass.convention: unknown convention 'enu'"},
      {"  - id: a\n" + Pixels() +
           "    ground_truth: {yaw_pitch_roll_deg: [0, 0, 0], position_mm: [0, 0, -5]}\n",
       "not in front of the camera"},
      {"  - id: a\n" + Pixels() + Truth() + "  - id: a\n" + Pixels() + Truth(),
       "duplicate case id"},
  };
  for (const auto& [text, expected] : cases) {
    std::string error;
    const std::string path = Write(text);
    EXPECT_FALSE(ReadStudyFile(path, &error)) << text;
    EXPECT_NE(error.find(path), std::string::npos) << error;
    EXPECT_NE(error.find(expected), std::string::npos)
        << "'" << error << "' lacks '" << expected << "'";
  }
  std::string error;
  EXPECT_FALSE(
      ReadStudyFile(Write("  - id: a\n" + Pixels() + Truth(), "trails: 10\n"), &error));
  EXPECT_NE(error.find("trails: unknown field"), std::string::npos) << error;
  EXPECT_FALSE(
      ReadStudyFile(Write("  - id: a\n    pixles: {}\n" + Pixels() + Truth()), &error));
  EXPECT_NE(error.find("case 'a'.pixles: unknown field"), std::string::npos) << error;
  EXPECT_FALSE(ReadStudyFile(Write("  - id: a\n" + Pixels() +
                                   "    ground_truth: {yaw_pitch_roll_deg: [0, 0, 0], "
                                   "position_mm: [0, 0, 1e12]}\n"),
                             &error));
  EXPECT_NE(error.find("magnitude above"), std::string::npos) << error;
  EXPECT_FALSE(ReadStudyFile(Write("  - id: a\n" + Pixels() + Truth(), "solver: magic\n"),
                             &error));
  EXPECT_NE(error.find("solver: unknown solver 'magic'"), std::string::npos) << error;
  EXPECT_FALSE(
      ReadStudyFile(Write("  - id: a\n" + Pixels() + Truth(), "trials: 0\n"), &error));
  EXPECT_NE(error.find("trials"), std::string::npos) << error;
  EXPECT_FALSE(ReadStudyFile(
      Write("  - id: a\n" + Pixels() + Truth(), "noise_levels_px: [-1]\n"), &error));
  EXPECT_NE(error.find("noise_levels_px"), std::string::npos) << error;
  EXPECT_FALSE(ReadStudyFile((dir / "none.yaml").string(), &error));
  EXPECT_NE(error.find("none.yaml"), std::string::npos) << error;
}

}  // namespace
}  // namespace dockbench::groundtest

namespace dockbench::groundtest {
namespace {

// A study built in memory (the Python module's cases) meets the rules the
// study file's parser applies; each broken rule is named.
TEST(StudySolver, EachNameReadsBackAndAnUnknownOneIsListedAgainstThem) {
  for (StudySolver solver :
       {StudySolver::kRpnp, StudySolver::kRpnpRefine, StudySolver::kOpenCvIterative,
        StudySolver::kOpenCvEpnp, StudySolver::kOpenCvSqpnp, StudySolver::kOpenCvIppe})
    EXPECT_EQ(ParseStudySolver(StudySolverName(solver)), solver);
  EXPECT_FALSE(ParseStudySolver("p3p"));
  EXPECT_EQ(UnknownStudySolver("p3p"),
            "unknown solver 'p3p' (rpnp, rpnp+refine, opencv-iterative, opencv-epnp, "
            "opencv-sqpnp, opencv-ippe)");
}

TEST(CheckStudy, InMemoryStudiesMeetTheFilesRules) {
  std::string error;
  const auto fixture = ReadStudyFile(kFixtures + "/groundtest/paper_cases.yaml", &error);
  ASSERT_TRUE(fixture) << error;
  EXPECT_TRUE(CheckStudy(*fixture, &error)) << error;
  const auto broken = [&](const std::function<void(Study*)>& edit) {
    Study s = *fixture;
    edit(&s);
    std::string why;
    EXPECT_FALSE(CheckStudy(s, &why));
    return why;
  };
  EXPECT_NE(broken([](Study* s) { s->cases[0].pixels_px.pop_back(); }).find("7 pixels"),
            std::string::npos);
  EXPECT_NE(broken([](Study* s) {
              std::swap(s->cases[0].landmark_ids[0], s->cases[0].landmark_ids[1]);
            }).find("layout order"),
            std::string::npos);
  EXPECT_NE(broken([](Study* s) {
              s->cases[0].pixels_px[2].x() = -5.0;
            }).find("row 2 is not a pixel inside"),
            std::string::npos);
  EXPECT_NE(broken([](Study* s) {
              s->cases[0].truth_cam_from_station.rotation *= 1.01;
            }).find("R_cam_station: not a rotation"),
            std::string::npos);
  EXPECT_NE(broken([](Study* s) {
              s->cases[0].truth_cam_from_station.translation.z() = -1;
            }).find("not in front"),
            std::string::npos);
  EXPECT_NE(broken([](Study* s) { s->cases.push_back(s->cases[0]); }).find("duplicate"),
            std::string::npos);
  EXPECT_NE(broken([](Study* s) { s->settings.trials = 0; }).find("trials"),
            std::string::npos);
  EXPECT_NE(broken([](Study* s) {
              s->settings.noise_levels_px = {-1.0};
            }).find("noise_levels_px"),
            std::string::npos);
  EXPECT_NE(broken([](Study* s) { s->cases.clear(); }).find("no cases"),
            std::string::npos);
  EXPECT_NE(broken([](Study* s) { s->settings.trials = 10000000; }).find("more than"),
            std::string::npos);
}

}  // namespace
}  // namespace dockbench::groundtest
