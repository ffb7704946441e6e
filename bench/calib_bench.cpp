// Calibration on one core (OpenCV's own threads off): target detection per
// image, and the solve side by side with cv::calibrateCamera on the same
// corners and flags. Sets: opencv-left (13 views, 9 x 6 chessboard,
// 640 x 480) and the six ChArUco views of fixtures/calib/charuco-cam2
// (1280 x 1024, partial views). dockbench's solve is timed without its
// optional OpenCV comparison (compare_with_opencv = false). Underwater:
// projection of one point through a flat port beside OpenCV's projectPoints
// of one point (pinhole, no refraction: OpenCV has no refractive model), and
// the refractive solve on laser3d-water (../shared/data through
// DOCKBENCH_SHARED_DATA; skipped without it).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "dockbench/calib/calibrate.h"
#include "dockbench/calib/detect.h"
#include "dockbench/calib/refractive.h"
#include "dockbench/calib/target.h"
#include "dockbench/io/image_io.h"
#include "dockbench/pose/synthetic.h"

namespace dockbench {
namespace {

struct Set {
  calib::CalibrationTarget target;
  std::vector<cv::Mat> images;
  std::vector<calib::CalibrationView> views;
  int width = 0, height = 0;
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image_points;
};

const Set& GetSet(const std::string& name) {
  static std::map<std::string, Set> sets;
  auto it = sets.find(name);
  if (it != sets.end()) return it->second;
  cv::setNumThreads(1);
  const std::string dir = std::string(DOCKBENCH_FIXTURES_DIR) + "/calib/" + name;
  std::string error;
  Set s;
  s.target = *calib::ReadTargetFile(dir + "/target.yaml", &error);
  for (const auto& path : io::ListImages(dir)) {
    s.images.push_back(cv::imread(path, cv::IMREAD_GRAYSCALE));
    const calib::ViewDetection d =
        calib::DetectTargetInImage(s.images.back(), path, s.target);
    if (!d.found) continue;
    s.width = d.width_px;
    s.height = d.height_px;
    s.views.push_back(calib::ViewFromDetection(d, s.target));
    s.object.emplace_back();
    s.image_points.emplace_back();
    for (std::size_t i = 0; i < s.views.back().object_points_mm.size(); ++i) {
      const auto& o = s.views.back().object_points_mm[i];
      const auto& p = s.views.back().image_points_px[i];
      s.object.back().emplace_back(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                   0.0f);
      s.image_points.back().emplace_back(static_cast<float>(p.x()),
                                         static_cast<float>(p.y()));
    }
  }
  return sets[name] = std::move(s);
}

const char* kSets[] = {"opencv-left", "charuco-cam2"};

void BM_Detect(benchmark::State& state) {
  const Set& s = GetSet(kSets[state.range(0)]);
  std::size_t i = 0;
  for (auto _ : state) {
    const calib::ViewDetection d =
        calib::DetectTargetInImage(s.images[i++ % s.images.size()], "x", s.target);
    benchmark::DoNotOptimize(d.corners_px.data());
  }
  state.SetLabel(std::string(kSets[state.range(0)]) + ", per image");
}
BENCHMARK(BM_Detect)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_DetectSectorBased(benchmark::State& state) {
  const Set& s = GetSet("opencv-left");
  calib::DetectionOptions o;
  o.use_sector_based = true;
  std::size_t i = 0;
  for (auto _ : state) {
    const calib::ViewDetection d =
        calib::DetectTargetInImage(s.images[i++ % s.images.size()], "x", s.target, o);
    benchmark::DoNotOptimize(d.corners_px.data());
  }
  state.SetLabel("opencv-left, findChessboardCornersSB, per image");
}
BENCHMARK(BM_DetectSectorBased)->Unit(benchmark::kMillisecond);

// range(0): set; range(1): 0 = 5 free coefficients, 1 = fix k3.
void BM_SolveDockbench(benchmark::State& state) {
  const Set& s = GetSet(kSets[state.range(0)]);
  calib::CalibrationOptions o;
  o.compare_with_opencv = false;
  o.fix_k3 = state.range(1) == 1;
  for (auto _ : state) {
    const calib::CalibrationResult r =
        calib::CalibrateCamera(s.views, s.width, s.height, o);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.rms_px);
  }
  state.SetLabel(std::string(kSets[state.range(0)]) +
                 (o.fix_k3 ? ", fix k3" : ", 5 coefficients"));
}
BENCHMARK(BM_SolveDockbench)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

void BM_SolveOpenCv(benchmark::State& state) {
  const Set& s = GetSet(kSets[state.range(0)]);
  const int flags = state.range(1) == 1 ? cv::CALIB_FIX_K3 : 0;
  for (auto _ : state) {
    cv::Mat K, dist;
    std::vector<cv::Mat> rvecs, tvecs;
    const double rms =
        cv::calibrateCamera(s.object, s.image_points, cv::Size(s.width, s.height), K,
                            dist, rvecs, tvecs, flags);
    benchmark::DoNotOptimize(rms);
  }
  state.SetLabel(std::string(kSets[state.range(0)]) +
                 (flags ? ", fix k3" : ", 5 coefficients"));
}
BENCHMARK(BM_SolveOpenCv)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

// The fisheye model against cv::fisheye::calibrate on the same corners.
void BM_SolveFisheye(benchmark::State& state) {
  const Set& s = GetSet("opencv-left");
  calib::CalibrationOptions o;
  o.compare_with_opencv = false;
  o.model = DistortionModel::kFisheye;
  for (auto _ : state) {
    const calib::CalibrationResult r =
        calib::CalibrateCamera(s.views, s.width, s.height, o);
    benchmark::DoNotOptimize(r.rms_px);
  }
  state.SetLabel("opencv-left, dockbench fisheye");
}
BENCHMARK(BM_SolveFisheye)->Unit(benchmark::kMillisecond);

void BM_SolveOpenCvFisheye(benchmark::State& state) {
  const Set& s = GetSet("opencv-left");
  std::vector<std::vector<cv::Point3d>> o3;
  std::vector<std::vector<cv::Point2d>> i2;
  for (std::size_t v = 0; v < s.object.size(); ++v) {
    o3.emplace_back(s.object[v].begin(), s.object[v].end());
    i2.emplace_back(s.image_points[v].begin(), s.image_points[v].end());
  }
  for (auto _ : state) {
    cv::Mat K, dist;
    std::vector<cv::Mat> rvecs, tvecs;
    const double rms = cv::fisheye::calibrate(
        o3, i2, cv::Size(s.width, s.height), K, dist, rvecs, tvecs,
        cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_FIX_SKEW);
    benchmark::DoNotOptimize(rms);
  }
  state.SetLabel("opencv-left, cv::fisheye::calibrate");
}
BENCHMARK(BM_SolveOpenCvFisheye)->Unit(benchmark::kMillisecond);

CameraModel PortCamera(double glass_mm) {
  CameraModel c = MakePinholeCamera(700.0, 1280, 960);
  c.distortion_model = DistortionModel::kRadTan;
  c.num_distortion = 5;
  c.distortion = {-0.12, 0.04, 0.0005, -0.0003, 0.0, 0, 0, 0};
  FlatPort port;
  port.distance_mm = 25.0;
  port.tilt_x_deg = 2.0;
  port.glass_thickness_mm = glass_mm;
  c.flat_port = port;
  return c;
}

std::vector<Eigen::Vector3d> WaterPoints() {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 256; ++i)
    points.emplace_back(-2000.0 + 16.0 * i, 1500.0 - 11.0 * i, 1000.0 + 50.0 * i);
  return points;
}

// range(0): glass thickness (mm).
void BM_ProjectThroughPort(benchmark::State& state) {
  const CameraModel camera = PortCamera(static_cast<double>(state.range(0)));
  const auto points = WaterPoints();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto px = Project(camera, points[i++ % points.size()]);
    benchmark::DoNotOptimize(px);
  }
  state.SetLabel(state.range(0) > 0 ? "flat port with glass, per point"
                                    : "flat port, per point");
}
BENCHMARK(BM_ProjectThroughPort)->Arg(0)->Arg(10);

// The dome-port set's housing, decentred as calib-water finds it there.
CameraModel DomeCamera() {
  CameraModel c = MakePinholeCamera(700.0, 1280, 960);
  c.distortion_model = DistortionModel::kRadTan;
  c.num_distortion = 5;
  c.distortion = {-0.12, 0.04, 0.0005, -0.0003, 0.0, 0, 0, 0};
  DomePort dome;
  dome.inner_radius_mm = 43.552;
  dome.outer_radius_mm = 47.302;
  dome.glass_index = 1.495;
  dome.camera_offset_mm = {-1.55, 1.06, 5.08};
  c.dome_port = dome;
  return c;
}

void BM_ProjectThroughDome(benchmark::State& state) {
  const CameraModel camera = DomeCamera();
  const auto points = WaterPoints();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto px = Project(camera, points[i++ % points.size()]);
    benchmark::DoNotOptimize(px);
  }
  state.SetLabel("dome port (decentred), per point");
}
BENCHMARK(BM_ProjectThroughDome);

void BM_OpenCvProjectPoint(benchmark::State& state) {
  const auto points = WaterPoints();
  const cv::Matx33d K(700, 0, 640, 0, 700, 480, 0, 0, 1);
  const std::vector<double> dist = {-0.12, 0.04, 0.0005, -0.0003, 0.0};
  const cv::Vec3d rvec(0, 0, 0), tvec(0, 0, 0);
  std::vector<cv::Point3d> one(1);
  std::vector<cv::Point2d> out;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& p = points[i++ % points.size()];
    one[0] = cv::Point3d(p.x(), p.y(), p.z());
    cv::projectPoints(one, rvec, tvec, K, dist, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetLabel("cv::projectPoints, pinhole, per point");
}
BENCHMARK(BM_OpenCvProjectPoint);

// The views of a shared set (../shared/data through DOCKBENCH_SHARED_DATA)
// that show the board; empty when the set is not there.
std::vector<calib::CalibrationView> SharedSetViews(
    const std::string& set, const calib::CalibrationTarget& board) {
  const char* root = std::getenv("DOCKBENCH_SHARED_DATA");
  std::vector<calib::CalibrationView> views;
  if (!root || !*root) return views;
  for (const auto& path : io::ListImages(std::string(root) + "/" + set)) {
    const calib::ViewDetection d = calib::DetectTarget(path, board);
    if (d.found) views.push_back(calib::ViewFromDetection(d, board));
  }
  return views;
}

calib::CalibrationTarget Chessboard(int cols, int rows, double square_mm) {
  calib::CalibrationTarget board;
  board.cols = cols;
  board.rows = rows;
  board.square_mm = square_mm;
  return board;
}

void BM_RefractiveSolveLaser3d(benchmark::State& state) {
  cv::setNumThreads(1);
  const calib::CalibrationTarget board = Chessboard(6, 5, 33.8);
  const auto water = SharedSetViews("laser3d-water", board);
  if (water.empty()) {
    state.SkipWithError("DOCKBENCH_SHARED_DATA/laser3d-* not available");
    return;
  }
  calib::CalibrationOptions air_options;
  air_options.fix_k3 = true;
  air_options.compare_with_opencv = false;
  const calib::CalibrationResult air =
      calib::CalibrateCamera(SharedSetViews("laser3d-air", board), 648, 486, air_options);
  calib::RefractiveOptions options;
  options.initial_port.distance_mm = 20.0;
  for (auto _ : state) {
    const calib::RefractiveResult r =
        calib::CalibrateFlatPort(air.camera, water, options);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.rms_px);
  }
  state.SetLabel("laser3d-water, 10 views x 30 corners: port + poses");
}
BENCHMARK(BM_RefractiveSolveLaser3d)->Unit(benchmark::kMillisecond);

// The dome-port set: calib-air on air/ (k3 held, as the source's), then the
// dome offset and every water view's pose on water/ (25 views x 48 corners).
void BM_DomeSolveDomePortSet(benchmark::State& state) {
  cv::setNumThreads(1);
  const calib::CalibrationTarget board = Chessboard(8, 6, 30.0);
  const auto water = SharedSetViews("dome-port/water", board);
  if (water.empty()) {
    state.SkipWithError("DOCKBENCH_SHARED_DATA/dome-port not available");
    return;
  }
  calib::CalibrationOptions air_options;
  air_options.fix_k3 = true;
  air_options.compare_with_opencv = false;
  const calib::CalibrationResult air = calib::CalibrateCamera(
      SharedSetViews("dome-port/air", board), 1440, 1080, air_options);
  calib::DomeRefractiveOptions options;
  options.initial_dome.inner_radius_mm = 43.552;
  options.initial_dome.outer_radius_mm = 47.302;
  options.initial_dome.glass_index = 1.495;
  for (auto _ : state) {
    const calib::RefractiveResult r =
        calib::CalibrateDomePort(air.camera, water, options);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.rms_px);
  }
  state.SetLabel("dome-port/water, 25 views x 48 corners: offset + poses");
}
BENCHMARK(BM_DomeSolveDomePortSet)->Unit(benchmark::kMillisecond);

// What a user does today instead: re-calibrate a pinhole on the same water
// corners with calibrateCamera (k3 held).
void BM_OpenCvPinholeDomePortWater(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto views = SharedSetViews("dome-port/water", Chessboard(8, 6, 30.0));
  if (views.empty()) {
    state.SkipWithError("DOCKBENCH_SHARED_DATA/dome-port not available");
    return;
  }
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (const calib::CalibrationView& v : views) {
    object.emplace_back();
    image.emplace_back();
    for (std::size_t i = 0; i < v.object_points_mm.size(); ++i) {
      object.back().emplace_back(v.object_points_mm[i].x(), v.object_points_mm[i].y(),
                                 v.object_points_mm[i].z());
      image.back().emplace_back(v.image_points_px[i].x(), v.image_points_px[i].y());
    }
  }
  for (auto _ : state) {
    cv::Mat K, dist;
    std::vector<cv::Mat> rvecs, tvecs;
    const double rms = cv::calibrateCamera(object, image, cv::Size(1440, 1080), K, dist,
                                           rvecs, tvecs, cv::CALIB_FIX_K3);
    benchmark::DoNotOptimize(rms);
  }
  state.SetLabel("dome-port/water, same corners: calibrateCamera, pinhole in water");
}
BENCHMARK(BM_OpenCvPinholeDomePortWater)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dockbench

BENCHMARK_MAIN();
