// `dockbench calib-air`, `calib-water` and `calib-compare` end to end.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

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

namespace fs = std::filesystem;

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
  const CliRun cmp =
      Dockbench({"calib-compare", out, left + "/left_intrinsics.yml", "--json"});
  ASSERT_EQ(cmp.code, 0) << cmp.err;
  EXPECT_LT(nlohmann::json::parse(cmp.out)["max_px"].get<double>(), 0.05);
  EXPECT_LE(nlohmann::json::parse(cmp.out)["aligned"]["rms_px"].get<double>(),
            nlohmann::json::parse(cmp.out)["rms_px"].get<double>());
  // Without --json: the summary a person reads.
  const CliRun summary = Dockbench({"calib-compare", out, left + "/left_intrinsics.yml"});
  ASSERT_EQ(summary.code, 0) << summary.err;
  EXPECT_NE(summary.out.find("  projection difference: mean "), std::string::npos)
      << summary.out;
  EXPECT_NE(summary.out.find("after the best rotation of the camera frame ("),
            std::string::npos)
      << summary.out;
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

  // An in-air calibration of another camera than the water views'.
  const std::string never = (dir / "never.yaml").string();
  const CliRun other =
      Dockbench({"calib-water", "--target", target, "--images", (dir / "water").string(),
                 "--air", kCamera, "-o", never});
  EXPECT_EQ(other.code, 2) << other.err;
  EXPECT_NE(
      other.err.find("the in-air calibration is 1280 x 960, the water images 640 x 480"),
      std::string::npos)
      << other.err;
  EXPECT_FALSE(fs::exists(never));
}

// calib-water's prediction from the in-air camera and the port alone, and
// its refusals (a missing --air or --port, a camera with a port where the
// in-air one belongs, a port file out of range): one line each, nothing
// written.
TEST_F(CliTest, CalibWaterPredictsWithoutImagesAndRefusesBadInput) {
  CameraModel air = MakePinholeCamera(520.0, 640, 480);
  CameraModel in_water = air;
  in_water.flat_port = FlatPort{};
  in_water.flat_port->distance_mm = 40.0;
  in_water.flat_port->glass_thickness_mm = 8.0;
  const std::string air_path = Write("air.yaml", io::CameraToRosYaml(air));
  const std::string out = Write("water.yaml", io::CameraToRosYaml(in_water));
  const std::string port_path = Write("port.yaml",
                                      "distance_mm: 15\nglass_thickness_mm: 8\nwater:\n  "
                                      "salinity_ppt: 35\n  temperature_c: 15\n");
  const std::string target =
      Write("board.yaml", "type: chessboard\ninner_corners: [9, 6]\nsquare_mm: 25\n");
  fs::create_directories(dir / "water");
  cv::imwrite((dir / "water" / "w0.png").string(),
              cv::Mat(480, 640, CV_8U, cv::Scalar(128)));
  // Prediction alone, no images.
  const CliRun predict =
      Dockbench({"calib-water", "--predict", "--air", air_path, "--port", port_path, "-o",
                 (dir / "predicted.yaml").string()});
  ASSERT_EQ(predict.code, 0) << predict.err;
  std::string error;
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

// A chessboard counted by its squares (10 x 7 for OpenCV's 9 x 6 board), or
// one short: said after the first three views, naming the count that is
// found, instead of "found in none" after the whole folder.
TEST_F(CliTest, CalibAirSaysWhenTheBoardWasCountedBySquares) {
  for (const auto& [counts, expected] : std::vector<std::pair<std::string, std::string>>{
           {"[10, 7]",
            "the chessboard 10 x 7 was found in none of the first 3 images, but "
            "is found as 9 x 6 inner corners in 3 of them: did you count "
            "squares?"},
           {"[8, 5]", "is found as 9 x 6 inner corners in 3 of them"}}) {
    const std::string target =
        Write("target.yaml",
              "type: chessboard\ninner_corners: " + counts + "\nsquare_mm: 25\n");
    const CliRun r = Dockbench({"calib-air", "--target", target, "--images",
                                kFixtures + "/calib/opencv-left", "--quiet", "-o",
                                (dir / "cam.yaml").string()});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "cam.yaml"));
  }
}

}  // namespace
}  // namespace dockbench
