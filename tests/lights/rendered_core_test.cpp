// Rendered truth for the core centre (lights/src/core_centre.h) and its
// sigma: the pool station's drawing rendered with a white ring just inside
// its lights (render::RimStructure: the real station's white funnel ends at
// 1027 mm, its lights sit at 1061) and the sensor's saturation spilling
// into every channel (the real LEDs' white cores), at random ranges,
// attitudes and gaps between the ring's edge and the lights' circle.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "dockbench/lights/detect.h"
#include "dockbench/pose/synthetic.h"
#include "dockbench/render/render.h"
#include "fixtures.h"
#include "pipeline.h"

namespace dockbench::lights {
namespace {

struct Errors {
  double sum_e2 = 0.0, sum_s2 = 0.0;
  int visible = 0, found = 0, within_1px = 0;
  void Add(double e, double s) {
    ++found;
    sum_e2 += e * e;
    sum_s2 += s * s;
    within_1px += e <= 1.0;
  }
  double RmsError() const { return std::sqrt(sum_e2 / std::max(found, 1)); }
  // What a stated sigma (per axis: the pose weighs u and v by it) is to be
  // compared with: the distance's RMS over the two axes.
  double RmsErrorPerAxis() const { return RmsError() / std::sqrt(2.0); }
  double RmsSigma() const { return std::sqrt(sum_s2 / std::max(found, 1)); }
};

// frames frames of the station 3.5-6 m off, turned up to 15 deg each way,
// the ring's outer edge a gap (drawn per frame from [min_gap, max_gap] mm)
// inside the lights' 1061 mm circle; max_gap 0: no ring.
Errors RenderedLightsBesideTheRim(int frames, double min_gap_mm, double max_gap_mm) {
  const CameraModel camera = test_fixtures::FixtureCamera();
  const Layout layout = test_fixtures::FixtureLayout("donn_pool_station_drawing");
  std::mt19937 rng(20261223);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  Errors errors;
  for (int i = 0; i < frames; ++i) {
    const double range = 3500.0 + 2500.0 * unit(rng);
    const double yaw = 30.0 * unit(rng) - 15.0, pitch = 30.0 * unit(rng) - 15.0;
    const double roll = 360.0 * unit(rng);
    Rigid3d pose;
    pose.rotation = (Eigen::AngleAxisd(yaw * M_PI / 180.0, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(pitch * M_PI / 180.0, Eigen::Vector3d::UnitX()) *
                     Eigen::AngleAxisd(roll * M_PI / 180.0, Eigen::Vector3d::UnitZ()))
                        .toRotationMatrix();
    pose.translation =
        Eigen::Vector3d(300.0 * unit(rng) - 150.0, 300.0 * unit(rng) - 150.0, range);
    render::RenderOptions o;
    o.seed = 1000 + i;
    o.power = 3.0;  // the LEDs' cores clip, as the footage's do
    o.saturation_spill = 0.5;
    if (max_gap_mm > 0.0) {
      o.rim.outer_radius_mm = 1061.0 - min_gap_mm - (max_gap_mm - min_gap_mm) * unit(rng);
      o.rim.inner_radius_mm = o.rim.outer_radius_mm - 250.0;
    }
    std::string error;
    const render::RenderedFrame frame =
        render::RenderStation(camera, layout, pose, o, &error);
    EXPECT_FALSE(frame.image.empty()) << error;
    const LightDetection d = DetectLights(frame.image, keyed);
    for (const render::RenderedLight& light : frame.lights) {
      if (!light.visible()) continue;
      ++errors.visible;
      const Blob* nearest = test_fixtures::NearestBlob(d.blobs, light.pixel);
      if (!nearest || (nearest->centroid_px - light.pixel).norm() > 8.0) continue;
      errors.Add((nearest->centroid_px - light.pixel).norm(), nearest->centroid_sigma_px);
    }
  }
  return errors;
}

void Print(const char* what, const Errors& e) {
  std::printf(
      "%s: %d of %d visible lights found; rms error %.3f px (%.3f per axis), within 1 px "
      "%.1f %%; rms stated sigma %.3f px (ratio per axis %.2f)\n",
      what, e.found, e.visible, e.RmsError(), e.RmsErrorPerAxis(),
      100.0 * e.within_1px / std::max(e.found, 1), e.RmsSigma(),
      e.RmsErrorPerAxis() / e.RmsSigma());
}

TEST(RenderedCores, TheStatedSigmaOfALightOnTheRimIsItsError) {
  const Errors clear = RenderedLightsBesideTheRim(40, 0.0, 0.0);
  Print("no rim", clear);
  EXPECT_GE(clear.found, 0.99 * clear.visible);
  // A white core with nothing beside it, centred by the window over its
  // flanks (core_centre.h): 0.026 px per axis (the 0.8-of-peak core's mean
  // shift alone: 0.047 px). Its sigma is the detector's 0.02 px floor, 1.28
  // of it (2.3 before): the keyed centroid's noise is below the floor, and
  // the window's own linearised noise, tried, states 0.013 px with the
  // sensor's noise told, half the error (the rest is where the light falls
  // on the grid).
  EXPECT_LT(clear.RmsErrorPerAxis(), 0.035);
  EXPECT_LT(clear.RmsErrorPerAxis() / clear.RmsSigma(), 1.5);
  const Errors on_rim = RenderedLightsBesideTheRim(40, 10.0, 60.0);
  Print("rim 10-60 mm inside the lights", on_rim);
  // Measured 2026-12-24: 263 of 320 found (a core that merges into the
  // rim's white is no keyed blob for one light in six), rms 1.78 px, 1.26
  // per axis; the stated sigma's rms 1.27 px (with the pull's term alone
  // 0.42 px, ratio 3.0: the merged core's term, which kMergedSigmaPx is set
  // by, is what makes it honest; docs/lights.md). Until then the distance
  // was compared with the sigma, which is per axis: 1.77 px stated, 0.71 of
  // it the error.
  EXPECT_GE(on_rim.found, 0.8 * on_rim.visible);
  EXPECT_LT(on_rim.RmsError(), 2.5);
  EXPECT_GT(on_rim.RmsErrorPerAxis() / on_rim.RmsSigma(), 0.8);
  EXPECT_LT(on_rim.RmsErrorPerAxis() / on_rim.RmsSigma(), 1.25);
}

// Whole lights without structure, as `pose --colour-key auto --shot-noise
// 0.01 --centroid-sigma-floor 0` detects them (the noise model alone, told
// the renderer's sensor noise): a centre's error is its noise, measured as
// the scatter between two renders of one pose with other seeds, and a bias
// that depends on where the light falls, which the noise model does not
// name but where the light clips; its stated sigma covers both to within
// a factor 1.5 at each range. Measured, clear water (keyed, pure blue, at
// 2.5-7 m: the excess's window, clipped from 4 m in; windowed at 10 m):
// bias 0.0045 / 0.0062 / 0.0028 / 0.0009 px, stated 1.25 / 0.96 / 1.11 /
// 1.00 times the error; coastal 0.0000 / 0.0000 / 0.0023 / 0.0019 since the
// water's map leaves out the halos (0.0014 / 0.0012 before, docs/lights.md
// "The halos' tiles"); 0.0027-0.0060 in both before the renderer blurred
// its discs before sampling them ("The renderer's blur"), which needed 16 x
// 16 points at a disc's edge where 4 x 4 now do. The noise is at most the
// error (a tenth over for what two estimates' sampling leaves, where
// there is no bias).
TEST(RenderedCores, ACentresErrorIsItsNoiseAndABiasOfItsPlaceAndItsSigmaCoversBoth) {
  const CameraModel camera = test_fixtures::FixtureCamera("donn_pool_720x576");
  const Layout layout = test_fixtures::FixtureLayout("donn_pool_station_drawing");
  DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  keyed.colour_key.fall_back_to_threshold = true;
  keyed.centroid_sigma_floor_px = 0.0;
  keyed.shot_noise = render::RenderOptions{}.shot_noise;
  for (const char* water : {"clear", "coastal"})
    for (const double range_mm : {2500.0, 4500.0, 7000.0, 10000.0}) {
      test_fixtures::SeedPairErrors errors;
      for (int i = 0; i < 25; ++i) {
        const Rigid3d pose = test_fixtures::FrontPose(range_mm + 10.0 * i, 7.0 * i);
        render::RenderOptions o;
        o.water = *render::WaterTypeByName(water);
        o.seed = 900 + i;
        const render::RenderedFrame f = render::RenderStation(camera, layout, pose, o);
        o.seed = 5000 + i;
        const render::RenderedFrame g = render::RenderStation(camera, layout, pose, o);
        errors.Add(f, DetectLights(f.image, keyed), DetectLights(g.image, keyed));
      }
      ASSERT_GT(errors.n, 300) << water << " " << range_mm;
      const double error = errors.Error(), noise = errors.Noise(),
                   stated = errors.Stated();
      std::printf(
          "%s water, %.1f m: error RMS per axis %.4f px, its noise %.4f, its bias %.4f, "
          "stated %.4f\n",
          water, range_mm / 1000.0, error, noise, errors.Bias(), stated);
      EXPECT_LT(noise, 1.1 * error) << water << " " << range_mm;
      EXPECT_GT(stated / error, 0.75) << water << " " << range_mm;
      EXPECT_LT(stated / error, 1.5) << water << " " << range_mm;
    }
}
// Near contact in coastal water (2.1 m: lights of 8 px radius, halos of 10
// px sigma, three of the six within 60 px of the frame's edge), each light's
// mean centre over 24 seeds against the truth: a halo below the threshold
// lifted the water's map unevenly about its light, and the window read the
// lift as the water's slope, 0.004-0.017 px per light (the mean's standard
// error about 0.0017) until the map left the halos out (docs/lights.md,
// "The halos' tiles"), 0.001-0.007 now.
TEST(RenderedCores, ANearLightIsNotLeanedByItsHalosLiftOfTheWater) {
  const CameraModel camera = test_fixtures::FixtureCamera("donn_pool_720x576");
  const Layout layout = test_fixtures::FixtureLayout("donn_pool_station_drawing");
  const Rigid3d pose =
      MakeCamFromStation({-2.2513, -0.2014, -1.8649}, {-170.45, 91.48, 2098.46});
  DetectorOptions o;
  o.centroid_sigma_floor_px = 0.0;
  o.shot_noise = render::RenderOptions{}.shot_noise;
  std::vector<Eigen::Vector2d> sum(layout.landmarks.size(), Eigen::Vector2d::Zero());
  std::vector<int> count(layout.landmarks.size(), 0);
  std::vector<Eigen::Vector2d> truth(layout.landmarks.size());
  const int seeds = 24;
  for (int seed = 1; seed <= seeds; ++seed) {
    render::RenderOptions ro;
    ro.water = *render::WaterTypeByName("coastal");
    ro.seed = seed;
    const render::RenderedFrame f = render::RenderStation(camera, layout, pose, ro);
    const LightDetection d = DetectLights(f.image, o);
    for (size_t i = 0; i < f.lights.size(); ++i) {
      const render::RenderedLight& l = f.lights[i];
      if (!l.visible()) continue;
      const Blob* b = test_fixtures::NearestBlob(d.blobs, l.pixel);
      if (!b || b->border_cut || (b->centroid_px - l.pixel).norm() > 1.0) continue;
      sum[i] += b->centroid_px;
      ++count[i];
      truth[i] = l.pixel;
    }
  }
  double sum2 = 0.0;
  int lights = 0;
  for (size_t i = 0; i < sum.size(); ++i) {
    if (count[i] < seeds) continue;
    ++lights;
    sum2 += (sum[i] / count[i] - truth[i]).squaredNorm();
  }
  const double rms = std::sqrt(sum2 / std::max(lights, 1));
  std::printf("near coastal lights: %d lights, mean centres %.4f px RMS off\n", lights,
              rms);
  EXPECT_GE(lights, 5);
  // Measured 0.0040 (the seeds' noise alone leaves about 0.0017); 0.0093
  // with the halos in the map.
  EXPECT_LT(rms, 0.006);
}
}  // namespace
}  // namespace dockbench::lights
