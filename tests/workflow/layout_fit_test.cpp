// The layout fit (bundle adjustment over frames) on synthetic ground truth:
// a station built off its drawing, seen in many frames with pixel noise.
#include "dockbench/workflow/layout_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "dockbench/io/camera_io.h"
#include "dockbench/lights/frame.h"
#include "dockbench/pose/synthetic.h"
#include "fixtures.h"
#include "test_random.h"

namespace dockbench::lights {
namespace {

using calib::FitLayout;
using calib::LayoutFitFrame;
using calib::LayoutFitOptions;
using calib::LayoutFitResult;
using calib::LayoutFitStatus;
using calib::LightFit;
using workflow::LayoutFitFrameOf;

CameraModel PoolCamera() { return test_fixtures::FixtureCamera("donn_pool_720x576"); }
Layout Drawing() { return test_fixtures::FixtureLayout("donn_pool_station_drawing"); }

// The built station: each light off the drawing by up to 40 mm (z too), then
// brought into the fit's gauge (centroid, Procrustes orientation and RMS
// radius of the drawing), where the fit must find it.
std::vector<Eigen::Vector3d> BuiltStationInTheGauge(const Layout& drawing,
                                                    std::mt19937_64* rng) {
  std::uniform_real_distribution<double> off(-40.0, 40.0);
  const std::vector<Eigen::Vector3d> q = drawing.Positions();
  std::vector<Eigen::Vector3d> p;
  // One draw per statement: the order of a call's arguments is the compiler's.
  for (const auto& x : q) {
    Eigen::Vector3d d;
    for (int k = 0; k < 3; ++k) d[k] = off(*rng);
    p.push_back(x + d);
  }
  Eigen::Vector3d cp = Eigen::Vector3d::Zero(), cq = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < q.size(); ++i) cp += p[i] / q.size(), cq += q[i] / q.size();
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  double rp = 0.0, rq = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    m += (q[i] - cq) * (p[i] - cp).transpose();
    rp += (p[i] - cp).squaredNorm();
    rq += (q[i] - cq).squaredNorm();
  }
  const Eigen::Matrix3d R_q_p = NearestRotation(m);  // rotates p's shape onto q's
  for (auto& x : p) x = cq + std::sqrt(rq / rp) * (R_q_p * (x - cp));
  return p;
}

struct Footage {
  std::vector<LayoutFitFrame> frames;
  std::vector<Rigid3d> truth;
};

Footage SeeIt(const CameraModel& camera, const Layout& drawing,
              const std::vector<Eigen::Vector3d>& built, double noise_px,
              std::mt19937_64* rng) {
  Footage f;
  std::normal_distribution<double> noise(0.0, noise_px);
  std::uniform_real_distribution<double> angle(-25.0, 25.0), lateral(-600.0, 600.0),
      range(3500.0, 7000.0);
  for (int k = 0; k < 24; ++k) {
    double a[3], t[3];
    for (double& v : a) v = angle(*rng);
    t[0] = lateral(*rng);
    t[1] = lateral(*rng);
    t[2] = range(*rng);
    const Rigid3d pose = MakeCamFromStation({a[0], a[1], a[2] / 3.0}, {t[0], t[1], t[2]});
    LayoutFitFrame frame;
    frame.name = "frame " + std::to_string(k);
    // The matcher's pose would come from the drawing: start a little off.
    frame.cam_from_station =
        MakeCamFromStation({1.0, -1.0, 0.5}, {20.0, -15.0, 40.0}) * pose;
    for (std::size_t i = 0; i < built.size(); ++i) {
      if ((k + i) % 5 == 0) continue;  // not every light in every frame
      const auto px = Project(camera, pose * built[i]);
      if (!px) continue;
      frame.landmark_ids.push_back(drawing.landmarks[i].id);
      const double du = noise(*rng), dv = noise(*rng);
      frame.pixels_px.push_back(*px + Eigen::Vector2d(du, dv));
      frame.sigmas_px.push_back(noise_px);
    }
    f.frames.push_back(frame);
    f.truth.push_back(pose);
  }
  return f;
}

TEST(LayoutFit, ABuiltStationOffItsDrawingIsRecoveredWithinItsSigmas) {
  std::mt19937_64 rng = test_random::TestRng();
  const CameraModel camera = PoolCamera();
  const Layout drawing = Drawing();
  const std::vector<Eigen::Vector3d> built = BuiltStationInTheGauge(drawing, &rng);
  const double noise_px = 0.3;
  const Footage footage = SeeIt(camera, drawing, built, noise_px, &rng);
  const LayoutFitResult r =
      FitLayout(camera, drawing, footage.frames, LayoutFitOptions{});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.frames_used.size(), footage.frames.size());
  // Posed on the drawing, residuals are several px; fitted, they are the noise.
  EXPECT_GT(r.rms_start_px, 3.0 * noise_px);
  EXPECT_NEAR(r.rms_fitted_px, noise_px, 0.3 * noise_px);
  for (std::size_t i = 0; i < built.size(); ++i) {
    const LightFit& l = r.lights[i];
    for (int k = 0; k < 3; ++k) {
      // Within 4 sigma per axis, and the sigma neither zero nor uselessly wide.
      EXPECT_LT(std::abs(l.fitted_mm[k] - built[i][k]), 4.0 * l.sigma_mm[k])
          << "light " << l.id << " axis " << k;
      EXPECT_GT(l.sigma_mm[k], 0.05);
      EXPECT_LT(l.sigma_mm[k], 15.0);
    }
    EXPECT_NEAR((l.fitted_mm - l.start_mm).norm(),
                (built[i] - drawing.Positions()[i]).norm(), 10.0);
  }
  // The poses come back too: a single frame of 6-7 lights at 0.3 px and
  // 3.5-7 m holds its rotation to about a degree (0.5-1.2 measured over
  // seeds; a pose's own uncertainty, not the fit's).
  for (std::size_t k = 0; k < footage.truth.size(); ++k) {
    EXPECT_LT((r.cam_from_station[k].translation - footage.truth[k].translation).norm(),
              30.0);
    EXPECT_LT(
        RotationDistanceRad(r.cam_from_station[k].rotation, footage.truth[k].rotation),
        2.0 * M_PI / 180.0);
  }
}

TEST(LayoutFit, AMeasuredDistanceSetsTheScaleAndPlanarKeepsZ) {
  std::mt19937_64 rng = test_random::TestRng();
  const CameraModel camera = PoolCamera();
  const Layout drawing = Drawing();
  const std::vector<Eigen::Vector3d> built = BuiltStationInTheGauge(drawing, &rng);
  const Footage footage = SeeIt(camera, drawing, built, 0.3, &rng);
  LayoutFitOptions o;
  o.scale_ids[0] = 1;
  o.scale_ids[1] = 5;
  o.scale_distance_mm = 2000.0;
  o.planar = true;
  const LayoutFitResult r = FitLayout(camera, drawing, footage.frames, o);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto p = r.layout.Positions();
  EXPECT_NEAR((p[drawing.IndexOf(1)] - p[drawing.IndexOf(5)]).norm(), 2000.0, 0.05);
  for (const auto& x : p) EXPECT_EQ(x.z(), 0.0);
  // A planar model of a station that is not planar fits worse than the free one.
  EXPECT_GT(r.rms_fitted_px, 0.45);
}

// A frame the fit cannot explain (wrong identities: each light given its
// neighbour's pixel) is dropped, and then counts for nothing: the fit and its sigmas are
// those of the footage without it.
TEST(LayoutFit, ADroppedFrameLeavesTheFitAndItsSigmasAsWithoutIt) {
  std::mt19937_64 rng = test_random::TestRng();
  const CameraModel camera = PoolCamera();
  const Layout drawing = Drawing();
  const std::vector<Eigen::Vector3d> built = BuiltStationInTheGauge(drawing, &rng);
  const Footage footage = SeeIt(camera, drawing, built, 0.3, &rng);
  LayoutFitFrame wrong = footage.frames[5];
  wrong.name = "wrong";
  std::rotate(wrong.pixels_px.begin(), wrong.pixels_px.begin() + 1,
              wrong.pixels_px.end());
  std::vector<LayoutFitFrame> with_wrong = footage.frames;
  with_wrong.push_back(wrong);
  const LayoutFitResult clean =
      FitLayout(camera, drawing, footage.frames, LayoutFitOptions{});
  const LayoutFitResult r = FitLayout(camera, drawing, with_wrong, LayoutFitOptions{});
  ASSERT_TRUE(clean.ok() && r.ok()) << clean.message << r.message;
  ASSERT_TRUE(clean.frames_rejected.empty());
  ASSERT_EQ(r.frames_rejected.size(), 1u);
  EXPECT_EQ(r.frames_rejected[0].first, "wrong");
  EXPECT_EQ(r.observations, clean.observations);
  for (std::size_t i = 0; i < built.size(); ++i) {
    EXPECT_LT((r.lights[i].fitted_mm - clean.lights[i].fitted_mm).norm(), 1e-3);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(r.lights[i].sigma_mm[k], clean.lights[i].sigma_mm[k],
                  1e-4 * clean.lights[i].sigma_mm[k]);
  }
}

TEST(LayoutFit, AFrameGivesItsMatchedLightsButNotOnesCutByTheEdge) {
  const Layout drawing = Drawing();
  FrameResult r;
  r.match.best.cam_from_station.translation = Eigen::Vector3d(10.0, 20.0, 4000.0);
  r.match.best.blob_of_light = {2, -1, 0, -1, -1, -1, 1, 3};
  for (int i = 0; i < 4; ++i) {
    Blob b;
    b.centroid_px = Eigen::Vector2d(100.0 + i, 200.0 + i);
    b.centroid_sigma_px = std::vector<double>{0.1, 0.2, 0.3, 0.4}[i];
    b.border_cut = i == 1;  // light 7's blob touches the edge
    r.detection.blobs.push_back(b);
  }
  const LayoutFitFrame f = LayoutFitFrameOf(r, drawing, "frame_1.jpg");
  EXPECT_EQ(f.name, "frame_1.jpg");
  EXPECT_EQ(f.cam_from_station.translation, r.match.best.cam_from_station.translation);
  EXPECT_EQ(f.landmark_ids, (std::vector<int>{1, 3, 8}));
  ASSERT_EQ(f.pixels_px.size(), 3u);
  EXPECT_EQ(f.pixels_px[0], Eigen::Vector2d(102.0, 202.0));
  EXPECT_EQ(f.pixels_px[2], Eigen::Vector2d(103.0, 203.0));
  EXPECT_EQ(f.sigmas_px, (std::vector<double>{0.3, 0.1, 0.4}));
}

// A light the second look found is left out too: found where the starting
// layout put it, it would pull the fit towards that layout.
TEST(LayoutFit, AFrameLeavesOutTheLightsItsSecondLookFound) {
  const Layout drawing = Drawing();
  FrameResult r;
  r.match.best.cam_from_station.translation = Eigen::Vector3d(10.0, 20.0, 4000.0);
  r.match.best.blob_of_light = {0, 1, 2, 3, -1, -1, -1, -1};
  for (int i = 0; i < 4; ++i) {
    Blob b;
    b.centroid_px = Eigen::Vector2d(100.0 + i, 200.0 + i);
    b.centroid_sigma_px = 0.2;
    b.found_at_prediction = i == 3;
    r.detection.blobs.push_back(b);
  }
  const LayoutFitFrame f = LayoutFitFrameOf(r, drawing, "frame_2.jpg");
  EXPECT_EQ(f.landmark_ids, (std::vector<int>{1, 2, 3}));
}

TEST(LayoutFit, BadInputGivesAStatusAndAMessage) {
  std::mt19937_64 rng = test_random::TestRng();
  const CameraModel camera = PoolCamera();
  const Layout drawing = Drawing();
  Footage footage = SeeIt(camera, drawing, drawing.Positions(), 0.3, &rng);
  LayoutFitResult r = FitLayout(camera, drawing, {footage.frames[0]}, LayoutFitOptions{});
  EXPECT_EQ(r.status, LayoutFitStatus::kTooFewFrames);
  EXPECT_NE(r.message.find("fewer than 2 frames"), std::string::npos);
  Footage bad = footage;
  bad.frames[3].landmark_ids[0] = 99;
  r = FitLayout(camera, drawing, bad.frames, LayoutFitOptions{});
  EXPECT_EQ(r.status, LayoutFitStatus::kInvalidInput);
  EXPECT_NE(r.message.find("frame 3: light id 99"), std::string::npos) << r.message;
  bad = footage;
  bad.frames[2].pixels_px[1].x() = std::nan("");
  EXPECT_EQ(FitLayout(camera, drawing, bad.frames, LayoutFitOptions{}).status,
            LayoutFitStatus::kInvalidInput);
  bad = footage;
  bad.frames[2].landmark_ids[1] = bad.frames[2].landmark_ids[0];
  EXPECT_EQ(FitLayout(camera, drawing, bad.frames, LayoutFitOptions{}).status,
            LayoutFitStatus::kInvalidInput);
  LayoutFitOptions o;
  o.scale_distance_mm = 100.0;  // ids equal
  EXPECT_EQ(FitLayout(camera, drawing, footage.frames, o).status,
            LayoutFitStatus::kInvalidInput);
  o.scale_ids[0] = 1;
  o.scale_ids[1] = 42;
  EXPECT_EQ(FitLayout(camera, drawing, footage.frames, o).status,
            LayoutFitStatus::kInvalidInput);
}

}  // namespace
}  // namespace dockbench::lights
