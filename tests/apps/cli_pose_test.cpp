// `dockbench pose` (and render, which feeds it frames) end to end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <tuple>

#include "cli_fixture.h"
#include "cli_run.h"
#include "dockbench/calib/detect.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/io/image_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/synthetic.h"
#include "dockbench/render/target.h"
#include "drawn_lights.h"

namespace dockbench {
namespace {

// The first light's true pixel in a render's truth_pixels.csv
// (frame,id,u,v); nullopt when the file has no such row.
std::optional<cv::Point2d> FirstTruthPixel(const std::string& frames) {
  std::ifstream truth(frames + "/truth_pixels.csv");
  std::string line;
  std::getline(truth, line);  // header
  if (!std::getline(truth, line)) return std::nullopt;
  std::vector<std::string> fields;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) fields.push_back(line);
  if (fields.size() != 4u) return std::nullopt;
  return cv::Point2d(std::stod(fields[2]), std::stod(fields[3]));
}

namespace fs = std::filesystem;

// The fixture's true poses (fixtures/README.md): yaw, pitch, roll, x, y, z.
const double kTruth[4][6] = {{0, 4.5, -0.8, 99.2, -73.6, 3686.5},
                             {18.9, -0.4, -2.3, -1212.8, -167.8, 3453.7},
                             {-12, 10, 40, 300, -200, 8000},
                             {5, -20, 170, -500, 400, 12000}};

TEST_F(CliTest, PoseOnFixtureRecoversTruthWithinPredictedSigma) {
  const CliRun r = Dockbench({"pose", "--camera", kCamera, "--layout", kLayout,
                              "--pixels", kPixels, "--pixel-sigma", "0.5"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  int frame = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    ASSERT_EQ(j["status"], "ok") << line;
    const auto t = j["pose"]["t_cam_station_mm"];
    const auto ypr = j["pose"]["yaw_pitch_roll_deg"];
    const auto sigma = j["sigma"];
    // 5 sigma: a fixed seed, so this either always passes or never does.
    EXPECT_NEAR(t[2].get<double>(), kTruth[frame][5], 5 * sigma["z_mm"].get<double>());
    EXPECT_NEAR(t[0].get<double>(), kTruth[frame][3], 5 * sigma["x_mm"].get<double>());
    EXPECT_NEAR(ypr[0].get<double>(), kTruth[frame][0],
                5 * sigma["yaw_deg"].get<double>());
    EXPECT_NEAR(ypr[2].get<double>(), kTruth[frame][2],
                5 * sigma["roll_deg"].get<double>());
    EXPECT_LT(j["rms_px"].get<double>(), 1.5);
    ++frame;
  }
  EXPECT_EQ(frame, 4);
}

TEST_F(CliTest, CsvOutputToFileAndOpenCvSolver) {
  const std::string out = (dir / "poses.csv").string();
  const CliRun r =
      Dockbench({"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", kPixels,
                 "--solver", "opencv-ippe", "--opencv-refine-lm", "-o", out});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out);
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("frame,status,solver", 0), 0u);
  int rows = 0;
  while (std::getline(in, row)) {
    EXPECT_NE(row.find(",ok,opencv-ippe+refine-lm,8,"), std::string::npos) << row;
    ++rows;
  }
  EXPECT_EQ(rows, 4);
}

TEST_F(CliTest, JsonLinesInputAndAllCandidates) {
  const std::string pixels = Write(
      "frame.jsonl",
      "{\"frame\": \"a\", \"pixels\": {\"0\": [829.26, 457.40], \"1\": [782.10, 572.76], "
      "\"2\": [667.86, 621.29], \"3\": [552.19, 574.96], \"4\": [503.74, 459.89], "
      "\"5\": [550.23, 344.49], \"6\": [665.73, 296.98], \"7\": [780.68, 343.19]}}\n");
  const CliRun r = Dockbench({"pose", "--camera", kCamera, "--layout", kLayout,
                              "--pixels", pixels, "--all-candidates", "--loss", "huber"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_GE(j["candidates"].size(), 1u);
}

TEST_F(CliTest, PartialFrameGetsItsOwnStatus) {
  const std::string pixels =
      Write("few.csv", "frame,id,u,v\nf,0,1,2\nf,1,3,4\nf,2,5,7\n");
  const CliRun r =
      Dockbench({"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", pixels});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "too_few_points");
}

// --rim and --saturation-spill: the funnel's white ring and a sensor whose
// clipped LED cores turn white (docs/lights.md); the pool station's drawing
// posed on such a frame; bad values named by their flag.
TEST_F(CliTest, RenderDrawsARimAndWhiteCoresThatPoseStillNames) {
  const std::string layout = kFixtures + "/layouts/donn_pool_station_drawing.yaml";
  const std::string frames = (dir / "rim").string();
  CliRun r = Dockbench({"render", "--camera", kCamera, "--layout", layout, "-o", frames,
                        "--pose", "0,5,0,100,-50,4500", "--rim", "800,1020",
                        "--saturation-spill", "0.5"});
  ASSERT_EQ(r.code, 0) << r.err;
  const cv::Mat image = cv::imread(frames + "/frame00000.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  // A light's core: its red far above what the same frame without the
  // spill has there (a pure blue LED's).
  const std::string pure = (dir / "pure").string();
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout", layout, "-o", pure,
                       "--pose", "0,5,0,100,-50,4500"})
                .code,
            0);
  const auto first = FirstTruthPixel(frames);
  ASSERT_TRUE(first);
  const cv::Point at(static_cast<int>(std::lround(first->x)),
                     static_cast<int>(std::lround(first->y)));
  const int red = image.at<cv::Vec3b>(at)[2];
  const int pure_red =
      cv::imread(pure + "/frame00000.png", cv::IMREAD_COLOR).at<cv::Vec3b>(at)[2];
  EXPECT_GT(red, pure_red + 30) << "red of a light's core";
  // The ring is white where it projects: the image's centre column crosses
  // it above and below the station's centre.
  int white_rows = 0;
  for (int row = 0; row < image.rows; ++row) {
    const cv::Vec3b p = image.at<cv::Vec3b>(row, image.cols / 2 + 8);
    white_rows += p[0] > 200 && p[1] > 200 && p[2] > 200;
  }
  EXPECT_GT(white_rows, 40);
  r = Dockbench({"pose", "--camera", kCamera, "--layout", layout, "--images", frames,
                 "--attitude-prior", "0,0,20", "--quiet", "-o", "-"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "ok") << r.out;
  for (const auto& [flag, value, message] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"--rim", "900,800", "--rim: rim: radii must be finite, 0 <= inner < outer"},
           {"--rim", "0,0", "--rim: the outer radius must be > 0 mm"},
           {"--saturation-spill", "2",
            "--saturation-spill: saturation_spill: must be in"},
           {"--supersample", "17", "--supersample: must be in [1, 16]"}}) {
    r = Dockbench({"render", "--camera", kCamera, "--layout", layout, "-o",
                   (dir / "bad").string(), "--pose", "0,5,0,100,-50,4500", flag, value});
    EXPECT_EQ(r.code, 2) << flag << " " << value;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "bad"));
  }
}

TEST_F(CliTest, RenderThenPoseOnImagesRecoversTheApproach) {
  const std::string layout = kFixtures + "/layouts/ring8_distinguished.yaml";
  const std::string frames = (dir / "frames").string();
  CliRun r = Dockbench({"render", "--camera", kCamera, "--layout", layout, "-o", frames,
                        "--approach", "12,3,4", "--surface", "1500", "--lamps", "2",
                        "--seed", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(frames + "/frame00003.png"));
  const std::string survey =
      Write("survey.yaml",
            "latitude_deg: 36\nlongitude_deg: 120\ndepth_m: 20\nheading_deg: 90\n");
  const std::string csv = (dir / "poses.csv").string();
  r = Dockbench({"pose", "--camera", kCamera, "--layout", layout, "--images", frames,
                 "-o", csv, "--track", "--survey", survey, "--annotate",
                 (dir / "annotated").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_NE(header.find("latitude_deg"), std::string::npos);
  std::ifstream truth(frames + "/truth_poses.csv");
  std::string truth_line;
  std::getline(truth, truth_line);
  int rows = 0;
  while (std::getline(in, line) && std::getline(truth, truth_line)) {
    ++rows;
    std::vector<std::string> cells, tcells;
    std::stringstream ss(line), ts(truth_line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    while (std::getline(ts, cell, ',')) tcells.push_back(cell);
    EXPECT_EQ(cells[0], tcells[0]);
    EXPECT_EQ(cells[1], "ok") << line;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(std::stod(cells[4 + k]), std::stod(tcells[1 + k]), 30.0) << line;
    EXPECT_NEAR(std::stod(cells[cells.size() - 4]), 20.0,
                3.0);  // depth_m: within a few metres of the station
  }
  EXPECT_EQ(rows, 4);
  EXPECT_TRUE(fs::exists(dir / "annotated" / "frame00000.png"));
}

// An option that is accepted acts: each option of one mode is refused in
// the other, with its name in the message (image mode used to accept and
// ignore --pixel-sigma, --loss, --loss-scale and --no-flip), and in pixel
// mode those four change the output.

TEST_F(CliTest, PoseOptionsActOrAreRefusedInEachMode) {
  const std::string frames = (dir / "frames").string();
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout", kLayout, "-o", frames,
                       "--pose", "0,0,0,0,0,5000"})
                .code,
            0);
  const std::string image = frames + "/frame00000.png";
  const std::vector<std::vector<std::string>> pixel_only = {{"--solver", "opencv-epnp"},
                                                            {"--opencv-refine-lm"},
                                                            {"--axis-pair", "1,2"},
                                                            {"--no-refine"},
                                                            {"--no-flip"},
                                                            {"--loss", "huber"},
                                                            {"--loss-scale", "3"},
                                                            {"--pixel-sigma", "0.5"},
                                                            {"--consistency-gate", "2"}};
  for (const auto& option : pixel_only) {
    std::vector<std::string> args = {"pose",  "--camera", kCamera, "--layout",
                                     kLayout, "--image",  image};
    args.insert(args.end(), option.begin(), option.end());
    const CliRun r = Dockbench(args);
    EXPECT_EQ(r.code, 2) << option[0] << ": " << r.err;
    EXPECT_NE(r.err.find(option[0] + ": apply to --pixels only"), std::string::npos)
        << r.err;
  }
  const std::vector<std::vector<std::string>> image_only = {
      {"--annotate", (dir / "a").string()},
      {"--track"},
      {"--roi", "0,0,100,100"},
      {"--frame-stride", "2"},
      {"--channel", "gray"},
      {"--merge", "none"},
      {"--threshold-window", "31"},
      {"--threshold-percent", "10"},
      {"--centroid-sigma", "0.3"},
      {"--layout-sigma", "20"},
      {"--colour-key", "blue"},
      {"--no-second-look"},
      {"--report", (dir / "r").string()},
      {"--no-plots"}};
  for (const auto& option : image_only) {
    std::vector<std::string> args = {"pose",  "--camera", kCamera, "--layout",
                                     kLayout, "--pixels", kPixels};
    args.insert(args.end(), option.begin(), option.end());
    const CliRun r = Dockbench(args);
    EXPECT_EQ(r.code, 2) << option[0] << ": " << r.err;
    EXPECT_NE(r.err.find(option[0] + ": apply to camera frames"), std::string::npos)
        << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "a"));
  EXPECT_FALSE(fs::exists(dir / "r"));
  // In image mode a report of the sequence.
  const CliRun report = Dockbench({"pose", "--camera", kCamera, "--layout", kLayout,
                                   "--images", frames, "--report", (dir / "r").string(),
                                   "--no-plots", "-o", (dir / "poses.jsonl").string()});
  EXPECT_EQ(report.code, 0) << report.err;
  EXPECT_TRUE(fs::exists(dir / "r" / "report.md"));
  EXPECT_TRUE(fs::exists(dir / "r" / "track.csv"));
  // In pixel mode each of the four changes what is written.
  auto pose = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"pose",  "--camera", kCamera, "--layout",
                                     kLayout, "--pixels", kPixels, "--all-candidates"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun r = Dockbench(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.out;
  };
  const std::string plain = pose({});
  for (const auto& extra :
       std::vector<std::vector<std::string>>{{"--pixel-sigma", "0.5"},
                                             {"--no-flip"},
                                             {"--no-refine"},
                                             {"--axis-pair", "1,5"},
                                             {"--attitude-prior", "0,0,10"},
                                             {"--loss", "huber"},
                                             {"--solver", "opencv-epnp"}})
    EXPECT_NE(pose(extra), plain) << extra[0];
  EXPECT_NE(pose({"--loss", "cauchy", "--loss-scale", "0.05"}),
            pose({"--loss", "cauchy"}));
  EXPECT_NE(pose({"--solver", "opencv-epnp", "--opencv-refine-lm"}),
            pose({"--solver", "opencv-epnp"}));
  // The gate acts on a fit near its threshold: at 0.01 px every frame fails it.
  EXPECT_NE(pose({"--pixel-sigma", "0.01", "--consistency-gate", "0"}),
            pose({"--pixel-sigma", "0.01"}));
}

// Within a mode, an option that would have no effect in the run is refused
// by name rather than accepted and ignored.

TEST_F(CliTest, PoseOptionsThatWouldNotActAreRefused) {
  const std::string frames = (dir / "frames").string();
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout", kLayout, "-o", frames,
                       "--pose", "0,0,0,0,0,5000"})
                .code,
            0);
  const std::vector<std::string> pixels = {"pose",  "--camera", kCamera, "--layout",
                                           kLayout, "--pixels", kPixels};
  const std::vector<std::string> images = {"pose",  "--camera", kCamera, "--layout",
                                           kLayout, "--images", frames};
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--format", "csv", "--all-candidates"}, "--all-candidates: lists the candidates"},
      {{"--solver", "opencv-ippe", "--no-refine"}, "--no-refine: apply to the dockbench"},
      {{"--solver", "opencv-ippe", "--no-flip", "--loss", "huber"},
       "--no-flip, --loss: apply to the dockbench solver"},
      {{"--solver", "opencv-ippe", "--pixel-sigma", "1"}, "--pixel-sigma: apply"},
      {{"--solver", "opencv-ippe", "--consistency-gate", "1"},
       "--consistency-gate: apply"},
      {{"--solver", "opencv-ippe", "--axis-pair", "1,2"}, "--axis-pair: apply"},
      {{"--solver", "opencv-ippe", "--attitude-prior", "0,0,10"},
       "--attitude-prior: apply"},
      {{"--opencv-refine-lm"}, "--opencv-refine-lm: applies to an OpenCV --solver"},
      {{"--loss-scale", "3"}, "--loss-scale: applies to a robust --loss"}};
  for (const auto& [extra, message] : cases) {
    std::vector<std::string> args = pixels;
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun r = Dockbench(args);
    EXPECT_EQ(r.code, 2) << extra[0];
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  for (const auto& [extra, message] :
       std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--frame-stride", "2"}, "--frame-stride: applies to --video"},
           {{"--no-plots"}, "--no-plots: applies to --report"},
           {{"--format", "csv", "--all-candidates"}, "--all-candidates: lists"}}) {
    std::vector<std::string> args = images;
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun r = Dockbench(args);
    EXPECT_EQ(r.code, 2) << extra[0];
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  const CliRun calib =
      Dockbench({"calib-air", "--target", kFixtures + "/calib/opencv-left/target.yaml",
                 "--images", kFixtures + "/calib/opencv-left", "--frame-stride", "2",
                 "-o", (dir / "c.yaml").string()});
  EXPECT_EQ(calib.code, 2);
  EXPECT_NE(calib.err.find("--frame-stride: applies to --video"), std::string::npos)
      << calib.err;
  EXPECT_FALSE(fs::exists(dir / "c.yaml"));
}

// Every image-mode option changes what is written (its time columns aside)
// on a frame where it can: a strut cuts one light in two and a lamp shines
// inside the ring, so each merging method acts.

TEST_F(CliTest, EveryImageModeOptionChangesTheOutput) {
  const std::string frames = (dir / "strut").string();
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout", kLayout, "-o", frames,
                       "--pose", "5,-3,10,100,-50,2000"})
                .code,
            0);
  const auto first = FirstTruthPixel(frames);
  ASSERT_TRUE(first);
  const cv::Point light(static_cast<int>(first->x), static_cast<int>(first->y));
  cv::Mat image = cv::imread(frames + "/frame00000.png", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(image.empty());
  cv::line(image, light + cv::Point(0, -40), light + cv::Point(0, 40), cv::Scalar::all(0),
           2);
  // A lamp inside the ring: k-means into eight clusters merges it into a light.
  cv::circle(image, cv::Point(640, 480), 10, cv::Scalar::all(255), cv::FILLED);
  ASSERT_TRUE(cv::imwrite(frames + "/frame00000.png", image));
  const std::string survey = (dir / "survey.yaml").string();
  std::ofstream(survey) << "latitude_deg: 36.06\nlongitude_deg: 120.32\ndepth_m: 12.5\n"
                           "heading_deg: 270\n";
  auto pose = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"pose",  "--camera", kCamera, "--layout",
                                     kLayout, "--images", frames};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun r = Dockbench(args);
    EXPECT_EQ(r.code, 0) << extra[0] << ": " << r.err;
    std::string out;
    std::stringstream lines(r.out);
    for (std::string l; std::getline(lines, l);) {
      nlohmann::json j = nlohmann::json::parse(l);
      j.erase("time_ms");
      out += j.dump() + "\n";
    }
    return out;
  };
  const std::string plain = pose({});
  ASSERT_FALSE(plain.empty());
  for (const auto& extra :
       std::vector<std::vector<std::string>>{{"--track"},
                                             {"--roi", "0,0,100,100"},
                                             {"--channel", "red"},
                                             {"--merge", "none"},
                                             {"--merge", "kmeans"},
                                             {"--threshold-window", "8"},
                                             {"--threshold-percent", "200"},
                                             {"--centroid-sigma", "0.3"},
                                             {"--layout-sigma", "20"},
                                             // the layout's lights are blue: the
                                             // key is the default (auto)
                                             {"--colour-key", "off"},
                                             {"--field", "even"},
                                             {"--attitude-prior", "5,10,5"},
                                             {"--survey", survey},
                                             {"--all-candidates"}})
    EXPECT_NE(pose(extra), plain) << extra[0];
  // The folder options write their folders; --no-plots leaves the plot out.
  const fs::path annotate = dir / "annotated", report = dir / "report",
                 bare = dir / "bare";
  EXPECT_EQ(pose({"--annotate", annotate.string()}), plain);
  EXPECT_TRUE(fs::exists(annotate / "frame00000.png"));
  pose({"--report", report.string()});
  pose({"--report", bare.string(), "--no-plots"});
  EXPECT_TRUE(fs::exists(report / "report.md"));
  EXPECT_TRUE(fs::exists(bare / "report.md"));
  EXPECT_TRUE(fs::exists(report / "track.png"));
  EXPECT_FALSE(fs::exists(bare / "track.png"));
}

TEST_F(CliTest, PoseSaysWhichLightTheSecondLookFoundAndNoSecondLookLeavesItOut) {
  std::string error;
  const auto camera = io::ReadCameraFile(kCamera, &error);
  const auto layout = io::ReadLayoutFile(kLayout, &error);
  ASSERT_TRUE(camera && layout) << error;
  const Rigid3d truth = MakeCamFromStation({8.0, -5.0, 10.0}, {150.0, -100.0, 3000.0});
  cv::Mat image(camera->height_px, camera->width_px, CV_8UC3, cv::Scalar(80, 100, 105));
  std::vector<Eigen::Vector2d> px;
  for (const auto& l : layout->landmarks) {
    px.push_back(*Project(*camera, truth * l.position_in_station_mm));
    test_fixtures::DrawBlueLed(&image, px.back(), 8.0);
  }
  test_fixtures::WashOutAndComb(&image, px[2], 13.0, 2);
  const fs::path frames = dir / "frames";
  fs::create_directories(frames);
  ASSERT_TRUE(cv::imwrite((frames / "frame.png").string(), image));
  const auto ypr = YawPitchRollFromRotation(truth.rotation);
  const std::string prior =
      std::to_string(ypr.pitch_deg) + "," + std::to_string(ypr.roll_deg) + ",5";
  auto lights = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args = {
        "pose",          "--camera",     kCamera, "--layout",         kLayout, "--images",
        frames.string(), "--colour-key", "blue",  "--attitude-prior", prior};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun r = Dockbench(args);
    EXPECT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "ok") << r.out;
    return j["lights"];
  };
  const nlohmann::json with = lights({});
  ASSERT_EQ(with.size(), 8u);
  int found = 0;
  for (const auto& l : with)
    if (l.value("found_at_prediction", false)) {
      ++found;
      EXPECT_EQ(l["id"], layout->landmarks[2].id);
      EXPECT_NEAR(l["pixel"][0].get<double>(), px[2].x(), 1.0);
      EXPECT_NEAR(l["pixel"][1].get<double>(), px[2].y(), 1.0);
    }
  EXPECT_EQ(found, 1);
  const nlohmann::json without = lights({"--no-second-look"});
  EXPECT_EQ(without.size(), 7u);
  for (const auto& l : without) EXPECT_FALSE(l.contains("found_at_prediction"));
}

TEST_F(CliTest, PoseOnImagesBadInput) {
  const std::string frames = (dir / "frames").string();
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout", kLayout, "-o", frames,
                       "--pose", "0,0,0,0,0,5000"})
                .code,
            0);
  const std::string bad = Write("broken.png", "not a png");
  struct Case {
    std::vector<std::string> extra;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{"--image", bad}, "broken.png: cannot read as an image"},
      {{"--image", frames + "/frame00000.png", "--pixels", kPixels}, "exactly one of"},
      {{"--images", (dir / "empty").string()}, "no images"},
      {{"--video", (dir / "none.avi").string()}, "none.avi: no such file"},
      {{"--video", bad}, "broken.png: no frame could be read"},
      {{"--image", frames + "/frame00000.png", "--roi", "1200,0,200,100"},
       "--roi: 200x100+1200+0 is not inside"},
      {{"--image", frames + "/frame00000.png", "--merge", "median"},
       "--merge: unknown merge 'median' (distance, kmeans, none)"},
      {{"--image", frames + "/frame00000.png", "--survey",
        Write("s.yaml", "latitude_deg: 1\n")},
       "s.yaml: longitude_deg: missing"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {"pose", "--camera", kCamera, "--layout", kLayout};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const CliRun r = Dockbench(args);
    EXPECT_EQ(r.code, 2) << c.expected;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // In a folder, an unreadable frame is a row with its status, not the end of the run.
  fs::copy_file(bad, frames + "/frame00001.png");
  const CliRun r =
      Dockbench({"pose", "--camera", kCamera, "--layout", kLayout, "--images", frames});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"status\":\"ambiguous\""), std::string::npos)
      << r.out;  // a symmetric ring
  EXPECT_NE(r.out.find("\"status\":\"invalid_image\""), std::string::npos) << r.out;
}

// Every image-mode run ends with one line on stderr, terminal or not:
// frames, time and the statuses; --quiet leaves it out.
TEST_F(CliTest, PoseOnImagesEndsWithAOneLineSummary) {
  const std::string frames = (dir / "frames").string();
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout",
                       kFixtures + "/layouts/ring8_distinguished.yaml", "-o", frames,
                       "--approach", "9,4,3"})
                .code,
            0);
  std::ofstream(dir / "frames" / "zz.png") << "not an image";
  const std::vector<std::string> args = {"pose",
                                         "--camera",
                                         kCamera,
                                         "--layout",
                                         kFixtures + "/layouts/ring8_distinguished.yaml",
                                         "--images",
                                         frames,
                                         "-o",
                                         (dir / "p.jsonl").string()};
  CliRun r = Dockbench(args);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::regex_search(
      r.err,
      std::regex("^pose: 4 frame\\(s\\) in [0-9.]+ s \\([0-9.]+ ms a frame, reading "
                 "included; detection through pose: median [0-9.]+ ms, worst "
                 "[0-9.]+ ms\\): invalid_image 1, ok 3\n$")))
      << r.err;
  std::vector<std::string> quiet = args;
  quiet.push_back("--quiet");
  fs::remove(dir / "p.jsonl");
  r = Dockbench(quiet);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

// pose --help ends with worked examples; each one runs as printed, from the
// repository's root (the footage one when the shared data is there).
TEST_F(CliTest, PoseHelpExamplesRunAsPrinted) {
  const CliRun help = Dockbench({"pose", "--help"});
  ASSERT_EQ(help.code, 0);
  std::istringstream lines(help.out);
  int ran = 0;
  const fs::path root = fs::path(kFixtures).parent_path();
  const fs::path old_cwd = fs::current_path();
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("  dockbench pose ", 0) != 0) continue;
    std::vector<std::string> args;
    std::istringstream words(line.substr(std::string("  dockbench ").size()));
    for (std::string w; words >> w;) {
      if (w.size() > 1 && w.front() == '\'' && w.back() == '\'')
        w = w.substr(1, w.size() - 2);
      if (w == "pool-report") w = (dir / "pool-report").string();
      args.push_back(w);
    }
    // The shared footage only through DOCKBENCH_SHARED_DATA, as every test.
    const auto images = std::find(args.begin(), args.end(), "--images");
    const std::string shared = "../shared/data/";
    if (images != args.end() && (images + 1)->rfind(shared, 0) == 0) {
      const char* data = std::getenv("DOCKBENCH_SHARED_DATA");
      if (!data || !*data) continue;  // skipped without the shared data
      *(images + 1) = std::string(data) + "/" + (images + 1)->substr(shared.size());
    }
    args.push_back("-o");
    args.push_back((dir / ("example" + std::to_string(ran) + ".jsonl")).string());
    args.push_back("--quiet");
    fs::current_path(root);
    const CliRun r = Dockbench(args);
    fs::current_path(old_cwd);
    EXPECT_EQ(r.code, 0) << line << ": " << r.err;
    EXPECT_NE(
        r.out.size() + fs::file_size(dir / ("example" + std::to_string(ran) + ".jsonl")),
        0u);
    ++ran;
  }
  const char* data = std::getenv("DOCKBENCH_SHARED_DATA");
  EXPECT_EQ(ran, data && *data ? 2 : 1) << help.out;
}

}  // namespace
}  // namespace dockbench

namespace dockbench {
namespace {

// pose --filter's times: a video's own rate without --fps, a pixels file's
// time_s column, and a one-line refusal where the frames have none.
TEST_F(CliTest, FilterTimesComeFromFpsTheVideoOrThePixelsFile) {
  const std::string layout = kFixtures + "/layouts/ring8_distinguished.yaml";
  const std::string frames = (dir / "frames").string();
  CliRun r = Dockbench({"render", "--camera", kCamera, "--layout", layout, "-o", frames,
                        "--approach", "8,6,4", "--seed", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  r = Dockbench({"pose", "--camera", kCamera, "--layout", layout, "--images", frames,
                 "--filter", "-o", "-"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "dockbench: --filter needs --fps (the frames' rate) or --times FILE: image "
            "files carry no times\n");
  // A times file: each image's own time, a gap included.
  const std::string times_file =
      Write("times.csv",
            "frame,time_s\nframe00000.png,0\nframe00001.png,0.1\nframe00002.png,"
            "0.45\nframe00003.png,0.5\n");
  r = Dockbench({"pose", "--camera", kCamera, "--layout", layout, "--images", frames,
                 "--filter", "--times", times_file, "--quiet", "-o", "-"});
  ASSERT_EQ(r.code, 0) << r.err;
  {
    std::istringstream rows(r.out);
    std::vector<double> given;
    for (std::string row; std::getline(rows, row);) {
      const auto j = nlohmann::json::parse(row);
      if (j["filter"].contains("time_s")) given.push_back(j["filter"]["time_s"]);
    }
    const std::vector<double> expected = {0.0, 0.1, 0.45, 0.5};
    ASSERT_EQ(given.size(), expected.size()) << r.out;
    for (std::size_t k = 0; k < given.size(); ++k)
      EXPECT_NEAR(given[k], expected[k], 1e-6);
  }
  const std::string short_times =
      Write("short.csv", "frame,time_s\nframe00000.png,0\nframe00001.png,0.1\n");
  r = Dockbench({"pose", "--camera", kCamera, "--layout", layout, "--images", frames,
                 "--filter", "--times", short_times, "-o", "-"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "dockbench: --times: " + short_times +
                       ": no time for frame 'frame00002.png'\n");
  r = Dockbench({"pose", "--camera", kCamera, "--layout", layout, "--images", frames,
                 "--times", times_file, "-o", "-"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--times: applies with --filter"), std::string::npos) << r.err;
  const std::string bad_times = Write("bad.csv", "frame,time_s\nframe00000.png,soon\n");
  r = Dockbench({"pose", "--camera", kCamera, "--layout", layout, "--images", frames,
                 "--filter", "--times", bad_times, "-o", "-"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(bad_times + ":2: column 'time_s': not a number: 'soon'"),
            std::string::npos)
      << r.err;
  const std::string video = (dir / "approach.avi").string();
  {
    cv::VideoWriter writer(video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0,
                           cv::Size(1280, 960), true);
    ASSERT_TRUE(writer.isOpened());
    for (int k = 0; k < 4; ++k) {
      char name[32];
      std::snprintf(name, sizeof(name), "/frame%05d.png", k);
      writer.write(cv::imread(frames + name, cv::IMREAD_COLOR));
    }
  }
  r = Dockbench({"pose", "--camera", kCamera, "--layout", layout, "--video", video,
                 "--filter", "--quiet", "-o", "-"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::vector<double> times;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j["filter"].contains("time_s")) times.push_back(j["filter"]["time_s"]);
  }
  ASSERT_GE(times.size(), 2u) << r.out;
  // The video's presentation times: 10 frames a second.
  EXPECT_NEAR(times[0], 0.0, 1e-9);
  EXPECT_NEAR(times[1] - times[0], 0.1, 1e-9);
  r = Dockbench({"pose", "--camera", kCamera, "--layout", layout, "--video", video,
                 "--filter", "--times", times_file, "-o", "-"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--times: applies to --images"), std::string::npos) << r.err;
  // --smooth FILE: a row a frame, only with --filter.
  const std::string smoothed = (dir / "smoothed.csv").string();
  r = Dockbench({"pose", "--camera", kCamera, "--layout", layout, "--images", frames,
                 "--filter", "--fps", "10", "--smooth", smoothed, "--quiet", "-o", "-"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream smoothed_rows(smoothed);
  std::string row;
  std::getline(smoothed_rows, row);
  EXPECT_EQ(row.rfind("frame,time_s,status,tx_mm", 0), 0u) << row;
  int rows = 0;
  while (std::getline(smoothed_rows, row)) {
    ++rows;
    EXPECT_NE(row.find(",smoothed,"), std::string::npos) << row;
  }
  EXPECT_EQ(rows, 4);
  r = Dockbench({"pose", "--camera", kCamera, "--layout", layout, "--images", frames,
                 "--smooth", (dir / "unused.csv").string(), "-o", "-"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--smooth: applies with --filter"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "unused.csv"));
  // A pixels file with its times; and one without, with no --fps.
  const std::string timed = Write("timed.csv",
                                  "frame,id,u,v,time_s\n"
                                  "a,0,600,400,0.5\na,1,700,400,0.5\na,2,700,500,0.5\n"
                                  "a,3,600,500,0.5\n");
  r = Dockbench({"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", timed,
                 "--filter", "--pixel-sigma", "0.5", "-o", "-"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"filter\":{"), std::string::npos) << r.out;
  r = Dockbench({"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", kPixels,
                 "--filter", "--pixel-sigma", "0.5", "-o", "-"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("approach_pixels.csv: frame 'pose1' has no time_s: give --fps"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace dockbench
