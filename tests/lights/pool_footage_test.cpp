// The lights pipeline and the layout fit on the real pool footage of
// ../shared/data/donn-pool (docs/lights.md). Skips without
// DOCKBENCH_SHARED_DATA. No pose ground truth exists for this footage: these
// tests hold what can be checked (no pose from the unlit clip, identities
// that fit, a layout fit that explains the frames better than the drawing).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "dockbench/io/camera_io.h"
#include "dockbench/lights/frame.h"
#include "dockbench/workflow/layout_fit.h"
#include "dockbench/workflow/pose_filter.h"
#include "dockbench/workflow/pose_frames.h"
#include "fixtures.h"
#include "pipeline.h"

namespace dockbench::lights {
namespace {

std::string Frames() {
  const char* root = std::getenv("DOCKBENCH_SHARED_DATA");
  if (!root || !*root) return "";
  const std::string dir = std::string(root) + "/donn-pool/frames";
  return std::filesystem::exists(dir + "/frame_6116.jpg") ? dir : "";
}

std::string Frame(const std::string& dir, int n) {
  return dir + "/frame_" + std::to_string(n) + ".jpg";
}

struct Pool {
  CameraModel camera;
  Layout layout;
  FramePipelineOptions options;
};

Pool PoolSetUp() {
  Pool p;
  std::string error;
  p.camera = test_fixtures::FixtureCamera("donn_pool_720x576");
  p.layout = test_fixtures::FixtureLayout("donn_pool_station_drawing");
  EXPECT_TRUE(ChooseColourKey(ColourKeyChoice::kLayout, p.layout,
                              &p.options.detector.colour_key, &error))
      << error;
  // The options docs/lights.md recommends for this footage: the station
  // hangs roughly upright, the drawing is a few centimetres off, identities
  // carry from frame to frame.
  p.options.match.attitude_prior = AttitudePrior{0.0, 0.0, 20.0};
  p.options.match.layout_sigma_mm = 40.0;
  p.options.track = true;
  return p;
}

TEST(PoolFootage, TheColourKeyFindsTheLedsAndNotTheFunnel) {
  const std::string dir = Frames();
  if (dir.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/donn-pool not available";
  const Pool pool = PoolSetUp();
  const cv::Mat image = cv::imread(Frame(dir, 6116), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  // The six visible LED cores of frame 6116, read by eye on 6x crops
  // (within about 2 px): the white core's centre inside each blue halo.
  const std::vector<Eigen::Vector2d> cores = {{487, 352}, {605, 337}, {671, 402},
                                              {428, 430}, {671, 521}, {436, 547}};
  const LightDetection d = DetectLights(image, pool.options.detector);
  ASSERT_EQ(d.status, DetectionStatus::kOk) << d.message;
  EXPECT_TRUE(d.colour_keyed);
  for (const auto& c : cores) {
    double best = 1e9;
    for (const auto& b : d.blobs) best = std::min(best, (b.centroid_px - c).norm());
    EXPECT_LT(best, 4.0) << c.transpose();
  }
  // Nothing on the saturated white funnel below the hub (e.g. 448, 515 and 620, 535,
  // where the adaptive threshold puts its two largest blobs).
  for (const auto& b : d.blobs) {
    EXPECT_GT((b.centroid_px - Eigen::Vector2d(448, 515)).norm(), 15.0);
    EXPECT_GT((b.centroid_px - Eigen::Vector2d(620, 535)).norm(), 15.0);
  }
}

TEST(PoolFootage, NoPoseFromTheUnlitClipAndPosesFromALitOne) {
  const std::string dir = Frames();
  if (dir.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/donn-pool not available";
  Pool pool = PoolSetUp();
  std::string error;
  auto pipeline = FramePipeline::Create(pool.camera, pool.layout, pool.options, &error);
  ASSERT_TRUE(pipeline) << error;
  for (int n = 6001; n <= 6010; ++n)
    EXPECT_FALSE(pipeline->Process(cv::imread(Frame(dir, n))).has_pose()) << n;
  int ok = 0;
  for (int n = 6110; n <= 6119; ++n) {
    const FrameResult f = pipeline->Process(cv::imread(Frame(dir, n)));
    ok += f.match.status == MatchStatus::kOk;
    if (f.match.status == MatchStatus::kOk) {
      EXPECT_LT(f.match.best.rms_px, 8.0) << n;
    }
  }
  // Measured: all 10 (clip 6101-6130: 30 of 30, docs/pool-footage/index.md).
  EXPECT_GE(ok, 9);
}

// Negatives: the unlit clip 6001-6030 and the pool's own calibration views
// (a checkerboard, no station, same camera and water), with the options
// docs/lights.md recommends, tracked and frame by frame. Before the
// unseen-lights check two views gave a pose: Image7 `ok` from six white
// squares, Image6 `ambiguous`.
TEST(PoolFootage, NoStationWhereThereIsNone) {
  const std::string dir = Frames();
  if (dir.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/donn-pool not available";
  const std::string views = dir + "/../calibration";
  std::vector<std::string> negatives;
  for (int n = 6001; n <= 6030; ++n) negatives.push_back(Frame(dir, n));
  for (int n = 1; n <= 15; ++n)
    negatives.push_back(views + "/Image" + std::to_string(n) + ".jpg");
  for (const bool track : {false, true}) {
    Pool pool = PoolSetUp();
    pool.options.track = track;
    std::string error;
    auto pipeline = FramePipeline::Create(pool.camera, pool.layout, pool.options, &error);
    ASSERT_TRUE(pipeline) << error;
    std::map<std::string, int> statuses;
    for (const std::string& path : negatives) {
      const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
      ASSERT_FALSE(image.empty()) << path;
      const FrameResult f = pipeline->Process(image);
      ++statuses[FrameStatusName(f.status)];
      EXPECT_FALSE(f.has_pose())
          << path << ": " << FrameStatusName(f.status) << " " << f.message;
    }
    std::string counts;
    for (const auto& [status, n] : statuses)
      counts += " " + status + " " + std::to_string(n);
    std::cout << "negatives (track " << track << "):" << counts << "\n";
  }
  // And the check costs the lit clips nothing: 6101-6130 still all ok.
  Pool pool = PoolSetUp();
  std::string error;
  auto pipeline = FramePipeline::Create(pool.camera, pool.layout, pool.options, &error);
  ASSERT_TRUE(pipeline) << error;
  for (int n = 6101; n <= 6130; ++n)
    EXPECT_TRUE(pipeline->Process(cv::imread(Frame(dir, n))).ok()) << n;
}

TEST(PoolFootage, TheFittedLayoutExplainsTheFramesBetterThanTheDrawing) {
  const std::string dir = Frames();
  if (dir.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/donn-pool not available";
  const Pool pool = PoolSetUp();
  std::vector<std::string> images;
  for (int n = 6101; n <= 6130; n += 2) images.push_back(Frame(dir, n));
  const workflow::LayoutFitFromImagesResult r =
      workflow::FitLayoutFromImages(pool.camera, pool.layout, images, pool.options, {});
  ASSERT_TRUE(r.fit.ok()) << r.fit.message;
  EXPECT_GE(r.fit.frames_used.size(), 10u);
  EXPECT_LT(r.fit.rms_fitted_px, r.fit.rms_start_px);
}

// How far the footage's centres scatter about one rigid station, a measure
// that owes nothing to labels: the layout fitted to the frames with five
// lights or more and status ok (34 frames, 194 lights) leaves 0.314 px RMS
// with the core centre's window over the flanks, 0.382 px with the
// 0.8-of-peak core alone (docs/pool-footage/layout-fit.md).
TEST(PoolFootage, TheCoresCentresAgreeWithOneRigidStation) {
  const std::string dir = Frames();
  if (dir.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/donn-pool not available";
  const Pool pool = PoolSetUp();
  std::vector<std::string> images;
  for (int n = 6001; n <= 6930; ++n)
    if (n % 100 >= 1 && n % 100 <= 30) images.push_back(Frame(dir, n));
  ASSERT_EQ(images.size(), 300u);
  // As scripts/pool-footage.sh runs `dockbench layout fit` (frames of 5
  // lights or more, the default).
  calib::LayoutFitOptions fit;
  fit.planar = true;
  fit.max_iterations = 1000;
  const workflow::LayoutFitFromImagesResult r =
      workflow::FitLayoutFromImages(pool.camera, pool.layout, images, pool.options, fit);
  ASSERT_TRUE(r.fit.ok()) << r.fit.message;
  std::printf("layout fit over the footage: %zu frames, %.3f px fitted\n",
              r.fit.frames_used.size(), r.fit.rms_fitted_px);
  EXPECT_GE(r.fit.frames_used.size(), 30u);
  EXPECT_LT(r.fit.rms_fitted_px, 0.35);
}

struct Label {
  int id = 0;
  Eigen::Vector2d pixel_px = Eigen::Vector2d::Zero();
  std::string source;
};

std::map<std::string, std::vector<Label>> ReadLabels() {
  std::ifstream in(std::string(DOCKBENCH_TESTS_DATA_DIR) + "/pool_labels.csv");
  std::map<std::string, std::vector<Label>> labels;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string frame, id, u, v, source;
    std::getline(ss, frame, ',');
    std::getline(ss, id, ',');
    std::getline(ss, u, ',');
    std::getline(ss, v, ',');
    std::getline(ss, source, ',');
    auto& list = labels[frame];
    if (std::stoi(id) >= 0)
      list.push_back({std::stoi(id), {std::stod(u), std::stod(v)}, source});
  }
  return labels;
}

// Every labeled light of a frame with at least 5 of them found and named as
// labeled; every frame with fewer than 4 lights in view without a pose.
// These labels' centres are the detector's of 2026-12-15, which lay up to
// 10 px off a core that touches the rim or a bracket (measured against the
// independent labels, LightCentresAreOnTheLedCores below): a light is found
// by the nearest blob within 15 px (a light cut by the edge: the old centre
// is its halo's, the new one its core's; 3 px for a centre read by eye), so this
// test holds the identities, and that one the centres. docs/lights.md,
// "Labels".
TEST(PoolFootage, LabeledLightsAreFoundAndNamed) {
  const std::string dir = Frames();
  if (dir.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/donn-pool not available";
  const auto labels = ReadLabels();
  ASSERT_EQ(labels.size(), 30u);
  const Pool pool = PoolSetUp();
  std::string error;
  int checked = 0, passed = 0;
  for (int clip = 6000; clip <= 6900; clip += 100) {
    auto pipeline = FramePipeline::Create(pool.camera, pool.layout, pool.options, &error);
    ASSERT_TRUE(pipeline) << error;
    for (int n = clip + 1; n <= clip + 25;
         ++n) {  // tracking runs from the clip's first frame
      const FrameResult f = pipeline->Process(cv::imread(Frame(dir, n)));
      const std::string name = "frame_" + std::to_string(n) + ".jpg";
      const auto it = labels.find(name);
      if (it == labels.end()) continue;
      const std::vector<Label>& lights = it->second;
      if (lights.size() < 4) {
        EXPECT_FALSE(f.has_pose())
            << name << ": " << lights.size() << " lights in view, yet " << f.status;
        continue;
      }
      if (lights.size() < 5) continue;
      ++checked;
      std::string why;
      for (const Label& l : lights) {
        const double tolerance = l.source == "read" ? 3.0 : 15.0;
        int nearest = -1;
        for (std::size_t b = 0; b < f.detection.blobs.size(); ++b)
          if ((f.detection.blobs[b].centroid_px - l.pixel_px).norm() <= tolerance &&
              (nearest < 0 ||
               (f.detection.blobs[b].centroid_px - l.pixel_px).norm() <
                   (f.detection.blobs[nearest].centroid_px - l.pixel_px).norm()))
            nearest = static_cast<int>(b);
        const int index = pool.layout.IndexOf(l.id);
        if (nearest < 0)
          why += " light " + std::to_string(l.id) + " not found;";
        else if (!f.has_pose() || f.match.best.blob_of_light[index] != nearest)
          why += " light " + std::to_string(l.id) + " not named;";
      }
      const bool ok = why.empty();
      passed += ok;
      EXPECT_TRUE(ok) << name << ":" << why;
    }
  }
  EXPECT_EQ(checked, 12);
  // 11 until the second look (2026-12-22): light 4 of 6415, combed on the
  // funnel's rim, was not keyed.
  EXPECT_EQ(passed, 12);
  std::printf(
      "pool labels: %d of %d frames with >= 5 labeled lights fully found and named\n",
      passed, checked);
}

// An ambiguous frame is a pose only when its alternatives agree on where the
// station is: frame 6704 (4 lights of the 4-fold ring) had its best and
// alternatives 6-8 m and 120-140 deg apart and was counted "with a pose";
// 6403's alternatives put the station 54 mm and 8.7 deg apart and keep it.
TEST(PoolFootage, AnAmbiguousFrameWhoseAlternativesAreMetresApartIsNoPose) {
  const std::string dir = Frames();
  if (dir.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/donn-pool not available";
  Pool pool = PoolSetUp();
  pool.options.track = false;
  std::string error;
  auto pipeline = FramePipeline::Create(pool.camera, pool.layout, pool.options, &error);
  ASSERT_TRUE(pipeline) << error;
  const FrameResult apart = pipeline->Process(cv::imread(Frame(dir, 6704)));
  EXPECT_EQ(apart.status, FrameStatus::kUndecided) << apart.message;
  EXPECT_FALSE(apart.has_pose());
  EXPECT_FALSE(apart.match.alternatives.empty());
  const FrameResult near = pipeline->Process(cv::imread(Frame(dir, 6403)));
  EXPECT_EQ(near.status, FrameStatus::kAmbiguous) << near.message;
  EXPECT_TRUE(near.has_pose());
  // With the test off, 6704 is ambiguous with a pose again.
  pool.options.max_ambiguous_offset = pool.options.max_ambiguous_axis_deg = -1.0;
  pipeline = FramePipeline::Create(pool.camera, pool.layout, pool.options, &error);
  ASSERT_TRUE(pipeline) << error;
  EXPECT_EQ(pipeline->Process(cv::imread(Frame(dir, 6704))).status,
            FrameStatus::kAmbiguous);
}

struct CoreLabel {
  std::string frame, kind;  // kind: clear, touching, merged (cut: no centre)
  Eigen::Vector2d pixel_px = Eigen::Vector2d::Zero();
};

// tests/data's pool_core_labels.csv or pool_plateau_labels.csv: frame, id,
// u_px, v_px, class first.
std::vector<CoreLabel> ReadCoreLabels(const std::string& file = "pool_core_labels.csv") {
  std::ifstream in(std::string(DOCKBENCH_TESTS_DATA_DIR) + "/" + file);
  std::vector<CoreLabel> labels;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string frame, id, u, v, kind;
    std::getline(ss, frame, ',');
    std::getline(ss, id, ',');
    std::getline(ss, u, ',');
    std::getline(ss, v, ',');
    std::getline(ss, kind, ',');
    if (kind == "cut") continue;
    labels.push_back({frame, kind, {std::stod(u), std::stod(v)}});
  }
  return labels;
}

struct CentreErrors {
  std::vector<double> error_px, normalised;
  double Within(double px) const {
    return std::count_if(error_px.begin(), error_px.end(),
                         [&](double e) { return e <= px; }) /
           static_cast<double>(std::max<std::size_t>(1, error_px.size()));
  }
  double Quantile(double q) const {
    std::vector<double> e = error_px;
    std::sort(e.begin(), e.end());
    return e.empty() ? 0.0 : e[static_cast<std::size_t>(q * (e.size() - 1))];
  }
};

// Each label's nearest detected light, the distance to it and over the two
// sigmas (the detector's stated one and the label's own, label_px by class),
// per class and for all; every label must have a light within 20 px.
std::map<std::string, CentreErrors> CentreErrorsAgainst(
    const std::string& dir, const std::vector<CoreLabel>& labels, const char* what) {
  Pool pool = PoolSetUp();
  pool.options.track = false;  // the labelled frames are 4-10 frames apart
  std::string error;
  auto pipeline = FramePipeline::Create(pool.camera, pool.layout, pool.options, &error);
  EXPECT_TRUE(pipeline) << error;
  std::map<std::string, CentreErrors> by_kind;
  if (!pipeline) return by_kind;
  std::string frame;
  FrameResult f;
  int lost = 0;
  for (const CoreLabel& l : labels) {
    if (l.frame != frame) {
      frame = l.frame;
      f = pipeline->Process(cv::imread(dir + "/" + frame));
    }
    const Blob* nearest = test_fixtures::NearestBlob(f.detection.blobs, l.pixel_px);
    const double e = nearest ? (nearest->centroid_px - l.pixel_px).norm() : HUGE_VAL;
    if (e > 20.0) {
      ++lost;
      ADD_FAILURE() << frame << ": no light within 20 px of " << l.pixel_px.transpose();
      continue;
    }
    // The label's own error: about 0.5 px on a clear core, 1-1.5 px where
    // structure touches it (the reviewer's reading). Both sigmas are per
    // axis: the distance over them is Rayleigh where they are right, median
    // sqrt(2 ln 2) = 1.18.
    const double label_px = l.kind == "clear" ? 0.5 : l.kind == "touching" ? 1.0 : 1.5;
    for (const std::string& kind : {l.kind, std::string("all")}) {
      by_kind[kind].error_px.push_back(e);
      by_kind[kind].normalised.push_back(
          e / std::hypot(nearest->centroid_sigma_px, label_px));
    }
  }
  EXPECT_EQ(lost, 0);
  for (const auto& [kind, errors] : by_kind) {
    std::vector<double> z = errors.normalised;
    std::sort(z.begin(), z.end());
    std::printf(
        "%s, %-8s %3zu lights: median %.2f px, p90 %.2f, max %.2f; within 2 px "
        "%.1f %%, 3 px %.1f %%; distance / sigma median %.2f (1.18 if the sigma is "
        "right)\n",
        what, kind.c_str(), errors.error_px.size(), errors.Quantile(0.5),
        errors.Quantile(0.9), errors.Quantile(1.0), 100.0 * errors.Within(2.0),
        100.0 * errors.Within(3.0), z[z.size() / 2]);
  }
  return by_kind;
}

// The centres against labels that do not come from the detector:
// tests/data/pool_core_labels.csv, each LED's core read on the red channel
// (a circle fitted to the core's outline where halo bounds it, reviewed by
// eye on 8x crops, read by eye where the fit was off: tests/data/README.md),
// 227 whole lights of 62 frames over the nine lit clips, 118 clear of any
// structure, 92 touching the rim, a bracket or a rope, 17 whose saturated
// core merges with the rim's. Measured 2026-12-24 (the core centre,
// lights/src/core_centre.h): within 2 px 93 % of the clear, 82.4 % of all,
// median 0.84 px, the worst 5.5 px (the blob's centroid: 81 % and 47 %,
// median 2.2 px, p90 8.4). The target, 95 % of all within 2 px, is
// not reached: the touching lights' labels are themselves good to 1-2 px,
// and a clear core's bright part sits 0.2-0.5 px below the centre of its
// half-height outline, the labels' (docs/lights.md).
TEST(PoolFootage, LightCentresAreOnTheLedCores) {
  const std::string dir = Frames();
  if (dir.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/donn-pool not available";
  const std::vector<CoreLabel> labels = ReadCoreLabels();
  ASSERT_EQ(labels.size(), 227u);
  std::map<std::string, CentreErrors> by_kind =
      CentreErrorsAgainst(dir, labels, "core centres");
  EXPECT_GE(by_kind["clear"].Within(2.0), 0.88);
  EXPECT_GE(by_kind["all"].Within(2.0), 0.78);
  EXPECT_GE(by_kind["all"].Within(3.0), 0.93);
  EXPECT_LE(by_kind["all"].Quantile(0.5), 1.2);
  // No light centred on the structure beside it (16 px off with the part
  // nearest the blob's centroid).
  EXPECT_LE(by_kind["all"].Quantile(1.0), 6.0);
  // The stated sigma of a touching or merged core covers what the structure
  // may have moved it by: its error is within 2.5 sigma (with the label's
  // own) for nine in ten.
  for (const std::string kind : {"touching", "merged"}) {
    const std::vector<double>& z = by_kind[kind].normalised;
    EXPECT_GE(std::count_if(z.begin(), z.end(), [](double v) { return v <= 2.5; }),
              0.9 * z.size())
        << kind;
  }
}

// A second definition that owes nothing to the detector either, the one
// issue 32 names for a clipped core: the centroid of the saturated red
// region within 4 px of each core label (tests/tools/led_core_labels.py
// plateau; tests/data/pool_plateau_labels.csv: 204 of the 227 lights, the
// others' cores do not clip or join the rim's white). The two definitions
// disagree with each other more than the detector does with either: the
// labels' outline centres are within 2 px of their plateaus for 78 % of the
// clear lights and 56 % of the touching ones (docs/lights.md). Measured
// 2026-12-24: the core centre within 2 px of the plateau for 96.1 % of the
// clear lights, 84.4 % of the touching ones, the worst 5.6 px.
TEST(PoolFootage, LightCentresAreOnTheSaturatedPlateaus) {
  const std::string dir = Frames();
  if (dir.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/donn-pool not available";
  const std::vector<CoreLabel> plateaus = ReadCoreLabels("pool_plateau_labels.csv");
  ASSERT_EQ(plateaus.size(), 204u);
  std::map<std::string, CentreErrors> by_kind =
      CentreErrorsAgainst(dir, plateaus, "plateaus");
  EXPECT_GE(by_kind["clear"].Within(2.0), 0.93);
  EXPECT_GE(by_kind["touching"].Within(2.0), 0.8);
  EXPECT_LE(by_kind["clear"].Quantile(0.5), 0.9);
  EXPECT_LE(by_kind["all"].Quantile(1.0), 6.0);
}

}  // namespace
}  // namespace dockbench::lights

namespace dockbench::lights {
namespace {

// The filter (pose --filter, docs/tracking.md) on each lit clip with the
// documented options at the footage's 60 frames a second: its track turns by
// less than 5 degrees between consecutive frames in at least 99 % of the
// pairs (the per-frame pose: one pair in four on clips 6401, 6701, 6901), and
// it starts on no negative (the unlit clip, the calibration views). No
// ground truth: smoothness and honesty are what can be held here.
TEST(PoolFootage, TheFilteredTrackIsSmoothAndStartsOnNoNegative) {
  const std::string dir = Frames();
  if (dir.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/donn-pool not available";
  workflow::PoseOptions o;
  o.colour_key = ColourKeyChoice::kLayout;
  o.attitude_prior = AttitudePrior{0.0, 0.0, 20.0};
  o.layout_sigma_mm = 40.0;
  o.track = true;
  o.filter = true;
  o.fps = 60.0;
  const CameraModel camera = test_fixtures::FixtureCamera("donn_pool_720x576");
  const Layout layout = test_fixtures::FixtureLayout("donn_pool_station_drawing");
  auto run = [&](const std::vector<std::string>& paths) {
    std::string error;
    auto poser = workflow::FramePoser::Create(camera, layout, o, &error);
    EXPECT_TRUE(poser) << error;
    std::vector<workflow::FramePose> out;
    for (const std::string& path : paths)
      out.push_back(poser->Process(path, cv::imread(path, cv::IMREAD_COLOR)));
    return out;
  };
  int pairs = 0, smooth = 0, raw_pairs = 0, raw_turns = 0;
  for (int clip = 6101; clip <= 6901; clip += 100) {
    std::vector<std::string> paths;
    for (int n = clip; n < clip + 30; ++n) paths.push_back(Frame(dir, n));
    const auto poses = run(paths);
    for (std::size_t k = 1; k < poses.size(); ++k) {
      const auto& a = *poses[k - 1].filter;
      const auto& b = *poses[k].filter;
      if (a.has_state && b.has_state) {
        ++pairs;
        smooth += RotationDistanceRad(a.state.R_station_cam, b.state.R_station_cam) <
                  5.0 * M_PI / 180.0;
      }
      if (poses[k - 1].has_pose() && poses[k].has_pose()) {
        ++raw_pairs;
        raw_turns +=
            RotationDistanceRad(poses[k - 1].lights.match.best.cam_from_station.rotation,
                                poses[k].lights.match.best.cam_from_station.rotation) >=
            5.0 * M_PI / 180.0;
      }
    }
  }
  std::cout << "filtered: " << smooth << " of " << pairs
            << " consecutive pairs turn by < 5 deg; per-frame: " << raw_turns << " of "
            << raw_pairs << " turn by more\n";
  EXPECT_GE(pairs, 190);  // measured 194: 6501 and 6601 never start (no pose in them)
  EXPECT_GE(smooth, 0.99 * pairs);
  std::vector<std::string> negatives;
  for (int n = 6001; n <= 6030; ++n) negatives.push_back(Frame(dir, n));
  for (int n = 1; n <= 15; ++n)
    negatives.push_back(dir + "/../calibration/Image" + std::to_string(n) + ".jpg");
  for (const workflow::FramePose& p : run(negatives))
    EXPECT_FALSE(p.filter->has_state)
        << p.frame << ": " << track::TrackStatusName(p.filter->status);
}

}  // namespace
}  // namespace dockbench::lights

namespace dockbench::lights {
namespace {

// The filter's look at its prediction on real frames: clip 6201 tracked,
// then in frame 6220 one light's blob taken out of the detection and the
// frame made a partial observation (as when the detection misses a light
// and too few remain for a pose): the look finds that light's core where
// the track puts it, within 2 px of the detector's own centre, and the
// update uses it.
TEST(PoolFootage, TheFilterLooksWhereItPredictsAMissedLight) {
  const std::string dir = Frames();
  if (dir.empty()) GTEST_SKIP() << "DOCKBENCH_SHARED_DATA/donn-pool not available";
  Pool pool = PoolSetUp();
  std::string error;
  auto pipeline = FramePipeline::Create(pool.camera, pool.layout, pool.options, &error);
  ASSERT_TRUE(pipeline) << error;
  workflow::PoseOptions o;
  o.filter = true;
  o.fps = 60.0;
  o.layout_sigma_mm = 40.0;
  o.attitude_prior = AttitudePrior{0.0, 0.0, 20.0};
  auto filter = workflow::PoseFilter::Create(pool.camera, pool.layout, o, 1, &error);
  ASSERT_TRUE(filter) << error;
  filter->LookWith(pool.options.detector);
  for (int n = 6201; n < 6220; ++n) {
    const cv::Mat image = cv::imread(Frame(dir, n), cv::IMREAD_COLOR);
    ASSERT_TRUE(filter->Step(pipeline->Process(image), std::nullopt, "", image).has_state)
        << n;
  }
  const cv::Mat image = cv::imread(Frame(dir, 6220), cv::IMREAD_COLOR);
  FrameResult f = pipeline->Process(image);
  ASSERT_TRUE(f.ok());
  ASSERT_GE(f.detection.blobs.size(), 4u);
  const Eigen::Vector2d removed = f.detection.blobs[1].centroid_px;
  f.detection.blobs.erase(f.detection.blobs.begin() + 1);
  f.status = FrameStatus::kPartialObservation;
  f.match.status = MatchStatus::kPartialObservation;
  const track::TrackStep step = filter->Step(f, std::nullopt, "", image);
  EXPECT_EQ(filter->found_at_prediction(), 1);
  bool used = false;
  for (const track::LightUse& u : step.lights)
    if (u.blob == static_cast<int>(f.detection.blobs.size())) {
      used = u.used;
      EXPECT_LT((u.pixel_px - removed).norm(), 2.0) << u.pixel_px.transpose();
    }
  EXPECT_TRUE(used);
}

}  // namespace
}  // namespace dockbench::lights
