// The `dockbench` command line end to end, through RunDockbench.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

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

namespace fs = std::filesystem;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("dockbench_cli_" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
  }
  fs::path dir;
};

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

TEST_F(CliTest, HelpOnEverySubcommand) {
  for (const char* sub : {"pose", "simulate", "groundtest", "layout", "calib-air",
                          "calib-water", "calib-compare", "render", "robustness"}) {
    const CliRun r = Dockbench({sub, "--help"});
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
    EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
  }
}

struct BadCase {
  std::vector<std::string> args;
  std::string expected;
};

TEST_F(CliTest, BadInputIsOneLineNamingTheCause) {
  const std::string bad_yaml = Write("bad.yaml", "camera_matrix: [1, 2\n");
  const std::string unknown_id = Write("unknown.csv", "frame,id,u,v\nf,9,1,2\n");
  const std::string out = (dir / "never.json").string();
  const std::vector<BadCase> cases = {
      {{}, "A subcommand is required"},
      {{"pose"}, "--camera is required"},
      {{"pose", "--camera", "/no/such.yaml", "--layout", kLayout, "--pixels", kPixels},
       "/no/such.yaml"},
      {{"pose", "--camera", bad_yaml, "--layout", kLayout, "--pixels", kPixels},
       "malformed YAML"},
      {{"pose", "--camera", kCamera, "--layout", bad_yaml, "--pixels", kPixels},
       "bad.yaml"},
      {{"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", unknown_id, "-o",
        out},
       "landmark id 9 is not in layout"},
      {{"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", kPixels, "--loss",
        "l1"},
       "--loss"},
      {{"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", kPixels, "--solver",
        "p3p"},
       "--solver"},
      {{"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", kPixels,
        "--attitude-prior", "0,0,-1"},
       "sigma_deg"},
      {{"simulate", "--camera", kCamera, "--layout", kLayout, "--pose=1,2,3"},
       "expected YAW"},
  };
  for (const auto& c : cases) {
    const CliRun r = Dockbench(c.args);
    EXPECT_NE(r.code, 0) << c.expected;
    EXPECT_EQ(r.err.rfind("dockbench: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos)
        << "'" << r.err << "' lacks '" << c.expected << "'";
  }
  EXPECT_FALSE(fs::exists(out)) << "a failed run left an output file";
}

TEST_F(CliTest, GroundtestWritesItsReportFolder) {
  const std::string out = (dir / "report").string();
  const CliRun r =
      Dockbench({"groundtest", kFixtures + "/groundtest/paper_cases.yaml", "-o", out,
                 "--trials", "20", "--quiet", "--no-plots", "--seed", "5"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("paper metric"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("seed 5"), std::string::npos) << r.err;
  for (const char* f :
       {"report.md", "summary.json", "summary.csv", "trials.csv", "table.tex"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  const auto summary =
      nlohmann::json::parse(std::ifstream(fs::path(out) / "summary.json"));
  EXPECT_EQ(summary["levels"].size(), 3u);
  EXPECT_EQ(summary["seed"], 5);
  EXPECT_EQ(summary["trials_per_level"], 20);
}

TEST_F(CliTest, GroundtestBadStudyLeavesNoReport) {
  const std::string study =
      Write("study.yaml", "camera: nowhere.yaml\nlayout: x.yaml\ncases: []\n");
  const std::string out = (dir / "report").string();
  const CliRun r = Dockbench({"groundtest", study, "-o", out});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("study.yaml: camera:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nowhere.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, LayoutCheckAndCompare) {
  const std::string camera = kFixtures + "/cameras/pinhole_1280x960_f1000.yaml";
  const std::string envelope =
      Write("env.yaml",
            "distances_m: [3, 12]\nbearings_deg: [0, 20]\ntrials_per_cell: 20\n"
            "requirements: [{range_m: 12, max_position_error_mm: 1000, "
            "max_rotation_error_deg: 90}]\n");
  const std::string out = (dir / "check").string();
  CliRun r = Dockbench({"layout", "check", "--layout", kLayout, "--camera", camera,
                        "--envelope", envelope, "-o", out, "--quiet", "--no-plots"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("PASS"), std::string::npos) << r.out;
  const auto report = nlohmann::json::parse(std::ifstream(fs::path(out) / "report.json"));
  EXPECT_EQ(report["layouts"][0]["cells"].size(), 4u);
  EXPECT_TRUE(report["layouts"][0]["symmetry"]["correspondence_ambiguous"].get<bool>());
  const std::string cmp = (dir / "compare").string();
  r = Dockbench({"layout", "compare", "--layouts", kLayout,
                 kFixtures + "/layouts/ring8_plus_offplane.yaml", "--camera", camera,
                 "--envelope", envelope, "-o", cmp, "--quiet", "--no-plots"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream md(fs::path(cmp) / "report.md");
  const std::string text((std::istreambuf_iterator<char>(md)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("ring8-plus-offplane"), std::string::npos);
  EXPECT_NE(text.find("paper-station"), std::string::npos);
  // Bad input: too few lights, an empty envelope.
  const std::string three = Write("three.yaml",
                                  "landmarks:\n  - {id: 0, position_mm: [0, 1, 0]}\n  - "
                                  "{id: 1, position_mm: [1, 0, 0]}\n"
                                  "  - {id: 2, position_mm: [2, 2, 0]}\n");
  r = Dockbench(
      {"layout", "check", "--layout", three, "--camera", camera, "--envelope", envelope});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("at least 4 landmarks"), std::string::npos) << r.err;
  const std::string empty = Write("empty.yaml", "distances_m: []\n");
  r = Dockbench(
      {"layout", "check", "--layout", kLayout, "--camera", camera, "--envelope", empty});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("envelope is empty"), std::string::npos) << r.err;
  r = Dockbench({"layout", "compare", "--layouts", kLayout, "--camera", camera,
                 "--envelope", envelope});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("at least two layouts"), std::string::npos) << r.err;
}

TEST_F(CliTest, LayoutReportIsByteIdenticalForAnyThreadCount) {
  const std::string camera = kFixtures + "/cameras/pinhole_1280x960_f1000.yaml";
  const std::string envelope =
      Write("env.yaml",
            "distances_m: [4, 9, 14]\nbearings_deg: [-10, 10]\ntrials_per_cell: 30\n"
            "pointing_jitter_deg: 1\nattitude_prior_sigma_deg: 1\nseed: 11\n");
  std::string text[2];
  for (int i = 0; i < 2; ++i) {
    const std::string out = (dir / ("t" + std::to_string(i))).string();
    const CliRun r = Dockbench({"layout", "check", "--layout", kLayout, "--camera",
                                camera, "--envelope", envelope, "-o", out, "--quiet",
                                "--no-plots", "--threads", i ? "2" : "1"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("seed 11"), std::string::npos) << r.err;
    std::ifstream in(fs::path(out) / "report.json");
    text[i].assign((std::istreambuf_iterator<char>(in)),
                   std::istreambuf_iterator<char>());
  }
  EXPECT_FALSE(text[0].empty());
  EXPECT_EQ(text[0], text[1]);
}

TEST_F(CliTest, GroundtestReportIsByteIdenticalForAnyThreadCount) {
  std::string text[2];
  for (int i = 0; i < 2; ++i) {
    const std::string out = (dir / ("g" + std::to_string(i))).string();
    const CliRun r = Dockbench({"groundtest", kFixtures + "/groundtest/paper_cases.yaml",
                                "-o", out, "--trials", "25", "--quiet", "--no-plots",
                                "--threads", i ? "2" : "1"});
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(fs::path(out) / "report.md");
    text[i].assign((std::istreambuf_iterator<char>(in)),
                   std::istreambuf_iterator<char>());
  }
  EXPECT_FALSE(text[0].empty());
  EXPECT_EQ(text[0], text[1]);
}

TEST_F(CliTest, CalibAirReproducesThePublishedIntrinsics) {
  const std::string left = kFixtures + "/calib/opencv-left";
  const std::string out = (dir / "left.yaml").string(),
                    report = (dir / "left.json").string();
  const std::string report_dir = (dir / "left-report").string();
  const CliRun r =
      Dockbench({"calib-air", "--target", left + "/target.yaml", "--images", left, "-o",
                 out, "--json", report, "--report", report_dir, "--fix-aspect-ratio",
                 "--subpix-eps", "0.1", "--quiet", "--folds", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::string error;
  const auto camera = io::ReadCameraFile(out, &error);
  ASSERT_TRUE(camera) << error;
  const auto published = io::ReadCameraFile(left + "/left_intrinsics.yml", &error);
  ASSERT_TRUE(published) << error;
  EXPECT_NEAR(camera->fx_px / published->fx_px, 1.0, 5e-4);
  EXPECT_NEAR(camera->cx_px, published->cx_px, 0.5);
  const auto j = nlohmann::json::parse(std::ifstream(report));
  EXPECT_NEAR(j["rms_px"].get<double>(), 0.39259, 1e-3);
  EXPECT_EQ(j["views"].size(), 13u);
  EXPECT_GT(j["cross_validation"]["test_rms_px"].get<double>(),
            j["cross_validation"]["train_rms_px"].get<double>());
  // Ours against the published file: the same camera to a hundredth of a pixel.
  const CliRun cmp = Dockbench({"calib-compare", out, left + "/left_intrinsics.yml"});
  ASSERT_EQ(cmp.code, 0) << cmp.err;
  EXPECT_LT(nlohmann::json::parse(cmp.out)["max_px"].get<double>(), 0.05);
  const CliRun bad = Dockbench({"calib-compare", out, kCamera});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("image sizes differ"), std::string::npos) << bad.err;
}

// The report folder holds the Markdown, the JSON and the four plots; a
// second run with other solver options reads the detection cache, and other
// detector settings invalidate it.
TEST_F(CliTest, CalibAirReportCacheAndVideo) {
  const std::string left = kFixtures + "/calib/opencv-left";
  const std::string out = (dir / "cam.yaml").string(),
                    cache = (dir / "cache.json").string();
  const std::string report = (dir / "report").string();
  const CliRun first =
      Dockbench({"calib-air", "--target", left + "/target.yaml", "--images", left, "-o",
                 out, "--cache", cache, "--report", report, "--quiet"});
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_EQ(first.out.find("from the cache"), std::string::npos);
  for (const char* f : {"report.md", "report.json", "residuals.png", "per_view_rms.png",
                        "coverage.png", "uncertainty.png"})
    EXPECT_TRUE(fs::exists(fs::path(report) / f)) << f;
  const auto j = nlohmann::json::parse(std::ifstream(fs::path(report) / "report.json"));
  EXPECT_EQ(j["views"].size(), 13u);
  EXPECT_GT(j["projection_uncertainty"]["max_px"].get<double>(),
            j["projection_uncertainty"]["centre_px"].get<double>());
  const CliRun second =
      Dockbench({"calib-air", "--target", left + "/target.yaml", "--images", left, "-o",
                 out, "--cache", cache, "--fix-k3", "--outlier-sigma", "5", "--quiet"});
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_NE(second.out.find("13 detections from the cache"), std::string::npos)
      << second.out;
  const CliRun third =
      Dockbench({"calib-air", "--target", left + "/target.yaml", "--images", left, "-o",
                 out, "--cache", cache, "--subpix-eps", "0.1"});
  ASSERT_EQ(third.code, 0) << third.err;
  EXPECT_EQ(third.out.find("from the cache"), std::string::npos);
  EXPECT_NE(third.err.find("another target or detector settings"), std::string::npos)
      << third.err;

  // The same images as a video (MJPEG), every second frame.
  const std::string video = (dir / "left.avi").string();
  {
    cv::VideoWriter writer(video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 5.0,
                           cv::Size(640, 480), false);
    ASSERT_TRUE(writer.isOpened());
    for (const auto& path : io::ListImages(left))
      writer.write(cv::imread(path, cv::IMREAD_GRAYSCALE));
  }
  const CliRun from_video =
      Dockbench({"calib-air", "--target", left + "/target.yaml", "--video", video,
                 "--frame-stride", "2", "-o", out, "--quiet"});
  ASSERT_EQ(from_video.code, 0) << from_video.err;
  EXPECT_NE(from_video.out.find("of 7 views"), std::string::npos) << from_video.out;
}

// calib-water on views rendered through a known flat port: the three
// models side by side, a camera file with the port that `dockbench pose`
// uses, and the prediction mode without images.
TEST_F(CliTest, CalibWaterModelsAndPoseThroughThePort) {
  CameraModel air = MakePinholeCamera(520.0, 640, 480);
  air.cx_px = 322.0;
  air.cy_px = 238.0;
  air.distortion_model = DistortionModel::kRadTan;
  air.num_distortion = 5;
  air.distortion = {-0.18, 0.05, 0.0004, -0.0002, 0.0, 0, 0, 0};
  FlatPort port;
  port.distance_mm = 40.0;
  port.tilt_x_deg = 2.0;
  port.glass_thickness_mm = 8.0;
  port.water_index = 1.337;
  CameraModel truth = air;
  truth.flat_port = port;
  calib::CalibrationTarget board;
  board.cols = 9;
  board.rows = 6;
  board.square_mm = 25.0;
  const render::TargetRenderer renderer(
      [&](const Eigen::Vector2d& px, Eigen::Vector3d* o, Eigen::Vector3d* d) {
        const PortRay ray = BackProjectWaterRay(truth, px);
        *o = ray.origin_mm;
        *d = ray.direction;
        return ray.ok();
      },
      640, 480, board,
      [] {
        render::TargetRenderOptions o;
        o.supersample = 1;  // enough for corners here, and fast under the sanitizers
        return o;
      }());
  fs::create_directories(dir / "water");
  const double poses[8][5] = {{10, -15, 5, -100, 700}, {-20, 10, -5, -150, 800},
                              {25, 20, 0, -80, 650},   {-15, -25, 8, -120, 900},
                              {5, 28, -3, -60, 750},   {-28, 0, 4, -110, 850},
                              {18, -8, -6, -90, 700},  {-8, 18, 2, -140, 950}};
  for (int i = 0; i < 8; ++i) {
    const Rigid3d pose = MakeCamFromStation({poses[i][0], poses[i][1], poses[i][2]},
                                            {poses[i][3], -60.0, poses[i][4]});
    cv::imwrite((dir / "water" / ("w" + std::to_string(i) + ".png")).string(),
                renderer.Render(pose, i));
  }
  const std::string air_path = Write("air.yaml", io::CameraToRosYaml(air));
  const std::string port_path = Write("port.yaml",
                                      "distance_mm: 15\nglass_thickness_mm: 8\nwater:\n  "
                                      "salinity_ppt: 35\n  temperature_c: 15\n");
  const std::string target =
      Write("board.yaml", "type: chessboard\ninner_corners: [9, 6]\nsquare_mm: 25\n");
  const std::string out = (dir / "water.yaml").string(),
                    report = (dir / "water-report").string();
  const CliRun r = Dockbench({"calib-water",
                              "--target",
                              target,
                              "--images",
                              (dir / "water").string(),
                              "--air",
                              air_path,
                              "--port",
                              port_path,
                              "--fix-k3",
                              "--folds",
                              "2",
                              "--layout",
                              kLayout,
                              "-o",
                              out,
                              "--pinhole-output",
                              (dir / "pinhole.yaml").string(),
                              "--report",
                              report,
                              "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::string error;
  const auto estimated = io::ReadCameraFile(out, &error);
  ASSERT_TRUE(estimated) << error;
  ASSERT_TRUE(estimated->flat_port);
  EXPECT_NEAR(estimated->flat_port->distance_mm, 40.0, 15.0);
  EXPECT_NEAR(estimated->flat_port->tilt_x_deg, 2.0, 1.0);
  EXPECT_TRUE(fs::exists(dir / "pinhole.yaml"));
  for (const char* f :
       {"report.md", "report.json", "pinhole/report.md", "pinhole/residuals.png"})
    EXPECT_TRUE(fs::exists(fs::path(report) / f)) << f;
  const auto j = nlohmann::json::parse(std::ifstream(fs::path(report) / "report.json"));
  EXPECT_TRUE(j["models"].contains("pinhole"));
  EXPECT_TRUE(j["models"].contains("refractive"));
  EXPECT_TRUE(j["models"].contains("predicted"));
  EXPECT_EQ(j["pinhole_error_by_range"]["rows"].size(), 7u);
  EXPECT_GT(j["models"]["refractive"]["cross_validation"]["test_rms_px"].get<double>(),
            0.0);
  // Sea water at 15 C from the port file's water block.
  EXPECT_NEAR(j["port_description"]["water_index"].get<double>(), 1.340, 0.002);

  // `dockbench pose` with the refractive camera file: pixels of the station
  // projected through the true port are posed through the estimated one.
  std::string layout_error;
  const auto layout = io::ReadLayoutFile(kLayout, &layout_error);
  ASSERT_TRUE(layout) << layout_error;
  const Rigid3d station = MakeCamFromStation({5.0, -3.0, 2.0}, {200.0, -100.0, 6000.0});
  std::ostringstream csv;
  csv << "frame,id,u,v\n";
  for (const auto& lm : layout->landmarks) {
    const auto px = Project(truth, station * lm.position_in_station_mm);
    ASSERT_TRUE(px);
    csv << "0," << lm.id << "," << px->x() << "," << px->y() << "\n";
  }
  const std::string pixels = Write("port_pixels.csv", csv.str());
  const CliRun pose =
      Dockbench({"pose", "--camera", out, "--layout", kLayout, "--pixels", pixels});
  ASSERT_EQ(pose.code, 0) << pose.err;
  const auto p = nlohmann::json::parse(pose.out);
  ASSERT_EQ(p["status"], "ok") << pose.out;
  EXPECT_NEAR(p["pose"]["t_cam_station_mm"][2].get<double>(), 6000.0, 60.0);

  // Prediction alone, no images.
  const CliRun predict =
      Dockbench({"calib-water", "--predict", "--air", air_path, "--port", port_path, "-o",
                 (dir / "predicted.yaml").string()});
  ASSERT_EQ(predict.code, 0) << predict.err;
  const auto predicted = io::ReadCameraFile((dir / "predicted.yaml").string(), &error);
  ASSERT_TRUE(predicted) << error;
  EXPECT_FALSE(predicted->flat_port);
  EXPECT_NEAR(predicted->fx_px / (520.0 * 1.340), 1.0, 0.02);

  const std::string never = (dir / "never.yaml").string();
  const std::vector<BadCase> cases = {
      {{"calib-water", "--target", target, "--images", (dir / "water").string(),
        "--model", "refractive", "-o", never},
       "the refractive model needs the in-air calibration (--air)"},
      {{"calib-water", "--predict", "--air", air_path, "-o", never},
       "needs --air (the in-air calibration) and --port"},
      {{"calib-water", "--target", target, "--images", (dir / "water").string(), "--air",
        out, "-o", never},
       "has a flat_port; --air takes the in-air calibration"},
      {{"calib-water", "--target", target, "--images", (dir / "water").string(), "--air",
        kCamera, "-o", never},
       "the in-air calibration is 1280 x 960, the water images 640 x 480"},
      {{"calib-water", "--predict", "--air", air_path, "--port",
        Write("p1.yaml", "distance_mm: 20\nwater_index: 1.6\n"), "-o", never},
       "water_index: must be in [1.29, 1.40]"},
      {{"calib-water", "--predict", "--air", air_path, "--port",
        Write("p2.yaml", "distance_mm: 20\ntilt_x_deg: 75\n"), "-o", never},
       "must be below 60 deg"},
      {{"calib-water", "--predict", "--air", air_path, "--port",
        Write("p3.yaml", "distance_mm: 20\nwater: {temperature_c: 45}\n"), "-o", never},
       "temperature 0-30 C"},
  };
  for (const auto& c : cases) {
    const CliRun bad = Dockbench(c.args);
    EXPECT_EQ(bad.code, 2) << c.expected << " / " << bad.err;
    EXPECT_NE(bad.err.find(c.expected), std::string::npos)
        << "'" << bad.err << "' lacks '" << c.expected << "'";
  }
  EXPECT_FALSE(fs::exists(never));
}

// The dome through the command line: calib-water fits the offset of
// rendered views through a decentred dome, the camera file it writes poses
// a station through the dome, --predict of a centred dome is the in-air
// camera, and flags of the other port are refused.
TEST_F(CliTest, CalibWaterDomeAndPoseThroughTheDome) {
  CameraModel air = MakePinholeCamera(520.0, 640, 480);
  air.cx_px = 322.0;
  air.cy_px = 238.0;
  air.distortion_model = DistortionModel::kRadTan;
  air.num_distortion = 5;
  air.distortion = {-0.18, 0.05, 0.0004, -0.0002, 0.0, 0, 0, 0};
  DomePort dome;
  dome.inner_radius_mm = 43.5;
  dome.outer_radius_mm = 47.3;
  dome.glass_index = 1.495;
  dome.camera_offset_mm = {1.0, -1.0, 5.0};
  CameraModel truth = air;
  truth.dome_port = dome;
  calib::CalibrationTarget board;
  board.cols = 9;
  board.rows = 6;
  board.square_mm = 25.0;
  const render::TargetRenderer renderer(
      [&](const Eigen::Vector2d& px, Eigen::Vector3d* o, Eigen::Vector3d* d) {
        const PortRay ray = BackProjectWaterRay(truth, px);
        *o = ray.origin_mm;
        *d = ray.direction;
        return ray.ok();
      },
      640, 480, board,
      [] {
        render::TargetRenderOptions o;
        o.supersample = 1;
        return o;
      }());
  fs::create_directories(dir / "water");
  // Near enough for squares of 20 px and more (cornerSubPix's window).
  const double poses[8][5] = {{10, -15, 5, -100, 450}, {-20, 10, -5, -130, 520},
                              {25, 20, 0, -80, 420},   {-15, -25, 8, -120, 580},
                              {5, 28, -3, -60, 480},   {-28, 0, 4, -110, 550},
                              {18, -8, -6, -90, 440},  {-8, 18, 2, -120, 600}};
  for (int i = 0; i < 8; ++i) {
    const Rigid3d pose = MakeCamFromStation({poses[i][0], poses[i][1], poses[i][2]},
                                            {poses[i][3], -60.0, poses[i][4]});
    cv::imwrite((dir / "water" / ("w" + std::to_string(i) + ".png")).string(),
                renderer.Render(pose, i));
  }
  const std::string air_path = Write("air.yaml", io::CameraToRosYaml(air));
  const std::string port_path =
      Write("dome.yaml",
            "type: dome\ninner_radius_mm: 43.5\nthickness_mm: 3.8\nglass_index: 1.495\n");
  const std::string target =
      Write("board.yaml", "type: chessboard\ninner_corners: [9, 6]\nsquare_mm: 25\n");
  const std::string out = (dir / "water.yaml").string(),
                    report = (dir / "water-report").string();
  const CliRun r =
      Dockbench({"calib-water", "--target", target, "--images", (dir / "water").string(),
                 "--air", air_path, "--port", port_path, "--fix-k3", "--folds", "2", "-o",
                 out, "--report", report, "--no-plots", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("dome port RMS"), std::string::npos) << r.out;
  std::string error;
  const auto estimated = io::ReadCameraFile(out, &error);
  ASSERT_TRUE(estimated) << error;
  ASSERT_TRUE(estimated->dome_port);
  EXPECT_NEAR(estimated->dome_port->camera_offset_mm.z(), 5.0, 1.0);
  const auto j = nlohmann::json::parse(std::ifstream(fs::path(report) / "report.json"));
  EXPECT_EQ(j["port_type"], "dome");
  EXPECT_TRUE(j["models"]["refractive"]["camera"].contains("dome_port"));
  EXPECT_GT(j["models"]["refractive"]["cross_validation"]["test_rms_px"].get<double>(),
            0.0);
  EXPECT_EQ(j["models"]["refractive"]["target_range_m"].size(), 2u);
  bool unchanged_scored = false;
  for (const auto& c : j["prediction_checks"])
    unchanged_scored = unchanged_scored || (c["name"].get<std::string>().rfind(
                                                "in-air intrinsics unchanged", 0) == 0 &&
                                            c.contains("water_views_rms_px"));
  EXPECT_TRUE(unchanged_scored) << j["prediction_checks"].dump();

  // `dockbench pose` through the dome of the camera file.
  std::string layout_error;
  const auto layout = io::ReadLayoutFile(kLayout, &layout_error);
  ASSERT_TRUE(layout) << layout_error;
  const Rigid3d station = MakeCamFromStation({5.0, -3.0, 2.0}, {200.0, -100.0, 6000.0});
  std::ostringstream csv;
  csv << "frame,id,u,v\n";
  for (const auto& lm : layout->landmarks) {
    const auto px = Project(truth, station * lm.position_in_station_mm);
    ASSERT_TRUE(px);
    csv << "0," << lm.id << "," << px->x() << "," << px->y() << "\n";
  }
  const CliRun pose = Dockbench({"pose", "--camera", out, "--layout", kLayout, "--pixels",
                                 Write("dome_pixels.csv", csv.str())});
  ASSERT_EQ(pose.code, 0) << pose.err;
  const auto p = nlohmann::json::parse(pose.out);
  ASSERT_EQ(p["status"], "ok") << pose.out;
  EXPECT_NEAR(p["pose"]["t_cam_station_mm"][2].get<double>(), 6000.0, 60.0);

  // A centred dome predicts the in-air camera itself.
  const CliRun predict =
      Dockbench({"calib-water", "--predict", "--air", air_path, "--port", port_path, "-o",
                 (dir / "predicted.yaml").string()});
  ASSERT_EQ(predict.code, 0) << predict.err;
  const auto predicted = io::ReadCameraFile((dir / "predicted.yaml").string(), &error);
  ASSERT_TRUE(predicted) << error;
  EXPECT_FALSE(predicted->HasPort());
  EXPECT_NEAR(predicted->fx_px, 520.0, 1e-6);

  const std::string never = (dir / "never.yaml").string();
  const std::string flat = Write("flat.yaml", "distance_mm: 20\n");
  const std::vector<BadCase> cases = {
      {{"calib-water", "--target", target, "--images", (dir / "water").string(), "--air",
        air_path, "--port", port_path, "--hold-distance", "-o", never},
       "--hold-distance / --hold-tilt: flat-port options"},
      {{"calib-water", "--target", target, "--images", (dir / "water").string(), "--air",
        air_path, "--port", flat, "--radius-tolerance", "0.5", "-o", never},
       "--hold-offset / --radius-tolerance: dome-port options"},
      {{"calib-water", "--target", target, "--images", (dir / "water").string(), "--air",
        out, "-o", never},
       "has a dome_port; --air takes the in-air calibration"},
      {{"calib-water", "--target", target, "--images", (dir / "water").string(), "--air",
        air_path, "--port", port_path, "--radius-tolerance", "3", "-o", never},
       "radius_tolerance_mm: must be below half the shell's thickness"},
      {{"calib-water", "--predict", "--air", air_path, "--port",
        Write("cyl.yaml", "type: cylinder\n"), "-o", never},
       "type: unknown port type 'cylinder' (flat, dome)"},
      {{"calib-water", "--predict", "--air", air_path, "--port",
        Write("inside.yaml",
              "inner_radius_mm: 40\nouter_radius_mm: 44\ncamera_offset_mm: [0, 0, 38]\n"),
        "-o", never},
       "the camera centre must lie inside the dome"},
  };
  for (const auto& c : cases) {
    const CliRun bad = Dockbench(c.args);
    EXPECT_EQ(bad.code, 2) << c.expected << " / " << bad.err;
    EXPECT_NE(bad.err.find(c.expected), std::string::npos)
        << "'" << bad.err << "' lacks '" << c.expected << "'";
  }
  EXPECT_FALSE(fs::exists(never));
}

TEST_F(CliTest, CalibAirBadInputNamesTheCause) {
  const std::string left = kFixtures + "/calib/opencv-left";
  const std::string target = left + "/target.yaml";
  const std::string out = (dir / "never.yaml").string();
  fs::create_directories(dir / "two");
  fs::copy_file(left + "/left01.jpg", dir / "two" / "a.jpg");
  fs::copy_file(left + "/left02.jpg", dir / "two" / "b.jpg");
  fs::create_directories(dir / "broken");
  fs::copy_file(left + "/left01.jpg", dir / "broken" / "a.jpg");
  std::ofstream(dir / "broken" / "b.png") << "not an image";
  // Images of another size: a 320 x 240 PGM written by hand.
  fs::create_directories(dir / "sizes");
  for (const char* f : {"left01.jpg", "left03.jpg"})
    fs::copy_file(left + "/" + f, dir / "sizes" / f);
  {
    std::ofstream pgm(dir / "sizes" / "small.pgm", std::ios::binary);
    pgm << "P5\n320 240\n255\n" << std::string(320 * 240, '\x80');
  }
  const std::string other_target =
      Write("t.yaml", "type: chessboard\ninner_corners: [12, 10]\nsquare_mm: 10\n");
  const std::vector<BadCase> cases = {
      {{"calib-air", "--target", target, "--images", (dir / "none").string(), "-o", out},
       "no images"},
      {{"calib-air", "--target", target, "--images", (dir / "two").string(), "-o", out,
        "--quiet"},
       "found in only 2 of 2 images"},
      {{"calib-air", "--target", target, "--images", (dir / "broken").string(), "-o", out,
        "--quiet"},
       "b.png"},
      {{"calib-air", "--target", Write("bad.yaml", "type: chessboard\n"), "--images",
        left, "-o", out},
       "inner_corners: missing"},
      {{"calib-air", "--target", other_target, "--images", (dir / "two").string(), "-o",
        out, "--quiet"},
       "found in none of 2 images"},
      {{"calib-air", "--target", target, "--images", (dir / "sizes").string(), "-o", out,
        "--quiet"},
       "small.pgm: image is 320 x 240, the others 640 x 480"},
      {{"calib-air", "--target", target, "--images", left, "--video",
        left + "/left01.jpg", "-o", out},
       "exactly one of --images and --video"},
      {{"calib-air", "--target", target, "--video", (dir / "none.avi").string(), "-o",
        out},
       "none.avi: no such file"},
      {{"calib-air", "--target", target, "--images", left, "-o", out, "--model",
        "fisheye", "--fix-k3"},
       "the fisheye model has neither"},
      {{"calib-air", "--target", target, "--images", left, "-o", out, "--outlier-sigma",
        "1"},
       "outlier_sigma"},
      {{"calib-air", "--target",
        Write("c.yaml", "type: charuco\nsquares: [5, 7]\nsquare_mm: 40\nmarker_mm: 30\n"),
        "--images", left, "-o", out},
       "dictionary: missing"},
  };
  for (const auto& c : cases) {
    const CliRun r = Dockbench(c.args);
    EXPECT_EQ(r.code, 2) << c.expected << " / " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos)
        << "'" << r.err << "' lacks '" << c.expected << "'";
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, LayoutRingWritesALoadableLayout) {
  const std::string out = (dir / "ring.yaml").string();
  const CliRun r =
      Dockbench({"layout", "ring", "--n", "6", "--radius", "400", "-o", out});
  ASSERT_EQ(r.code, 0) << r.err;
  std::string error;
  const auto l = io::ReadLayoutFile(out, &error);
  ASSERT_TRUE(l) << error;
  EXPECT_EQ(l->landmarks.size(), 6u);
  EXPECT_NEAR(l->landmarks[2].position_in_station_mm.norm(), 400.0, 1e-6);
}

TEST_F(CliTest, SimulateIsDeterministicForASeed) {
  auto run = [&](const char* seed) {
    return Dockbench({"simulate", "--camera", kCamera, "--layout", kLayout,
                      "--pose=10,5,30,0,0,5000", "--sigma", "1", "--seed", seed})
        .out;
  };
  EXPECT_EQ(run("3"), run("3"));
  EXPECT_NE(run("3"), run("4"));
  EXPECT_NE(run("3").find("seed 3"), std::string::npos);
}

// Rendered frames through `dockbench pose --images`: the CSV has a row per
// frame with the pose the renderer used, and the navigation fix.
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
  std::ifstream truth(frames + "/truth_pixels.csv");
  std::string line;
  std::getline(truth, line);  // header
  ASSERT_TRUE(std::getline(truth, line));
  std::vector<std::string> fields;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) fields.push_back(line);
  ASSERT_EQ(fields.size(), 4u);
  const cv::Point light(static_cast<int>(std::stod(fields[2])),
                        static_cast<int>(std::stod(fields[3])));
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
                                             {"--colour-key", "blue"},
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

TEST_F(CliTest, LayoutFitFromRenderedFramesAndBadInput) {
  // A ring with one distinguished light, so that every frame's identities are decided.
  const std::string distinguished = kFixtures + "/layouts/ring8_distinguished.yaml";
  const std::string frames = (dir / "frames").string();
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout", distinguished, "-o",
                       frames, "--approach", "9,4,8"})
                .code,
            0);
  const std::string fitted = (dir / "fitted.yaml").string(),
                    report = (dir / "fit.md").string();
  const CliRun r =
      Dockbench({"layout", "fit", "--camera", kCamera, "--layout", distinguished,
                 "--images", frames, "-o", fitted, "--report", report, "--track"});
  ASSERT_EQ(r.code, 0) << r.err;
  // Rendered from the layout itself: the fit has nothing to move.
  std::string error;
  const auto start = io::ReadLayoutFile(distinguished, &error);
  const auto layout = io::ReadLayoutFile(fitted, &error);
  ASSERT_TRUE(start && layout) << error;
  for (std::size_t i = 0; i < start->landmarks.size(); ++i)
    EXPECT_LT((layout->landmarks[i].position_in_station_mm -
               start->landmarks[i].position_in_station_mm)
                  .norm(),
              5.0);
  std::ifstream md(report);
  const std::string text((std::istreambuf_iterator<char>(md)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| id | start x, y, z (mm) |"), std::string::npos) << text;
  struct Case {
    std::vector<std::string> extra;
    std::string message;
  };
  for (const Case& c : std::vector<Case>{
           {{"--images", (dir / "none").string()}, "no image"},
           {{"--images", frames, "--scale-distance", "1,1,100"},
            "the two light ids must differ"},
           {{"--images", frames, "--scale-distance", "1,99,100"}, "not in the layout"},
           {{"--images", frames, "--camera-output", (dir / "c.yaml").string()},
            "only with --free-intrinsics"},
           {{"--images", frames, "--colour-key", "layout"},
            "does not give one light colour"}}) {
    // ring4.yaml names no colour; the other cases fail before the layout matters.
    std::vector<std::string> args = {"layout",   "fit",
                                     "--camera", kCamera,
                                     "--layout", kFixtures + "/layouts/ring4.yaml",
                                     "-o",       (dir / "bad.yaml").string()};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const CliRun bad = Dockbench(args);
    EXPECT_EQ(bad.code, 2) << c.message << ": " << bad.err;
    EXPECT_NE(bad.err.find(c.message), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(dir / "bad.yaml"));
  }
}

// The second look on a frame of the paper's ring drawn as pool LEDs, one
// of them washed out and combed as on the funnel's rim: the output names the
// light it found where the pose put it; --no-second-look leaves it out.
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
       "--merge: unknown method"},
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

TEST_F(CliTest, RobustnessTableIsDeterministic) {
  const std::vector<std::string> args = {"robustness",
                                         "--camera",
                                         kCamera,
                                         "--layout",
                                         kFixtures + "/layouts/ring8_distinguished.yaml",
                                         "--trials",
                                         "1",
                                         "--ranges",
                                         "4"};
  const CliRun a = Dockbench(args), b = Dockbench(args);
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out.find("| none | 0 | 100 % |"), std::string::npos) << a.out;
}

}  // namespace
}  // namespace dockbench
