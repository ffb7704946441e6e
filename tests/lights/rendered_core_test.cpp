// Rendered truth for the core centre (lights/src/core_centre.h) and its
// sigma: the pool station's drawing rendered with a white ring just inside
// its lights (render::RimStructure: the real station's white funnel ends at
// 1027 mm, its lights sit at 1061) and the sensor's saturation spilling
// into every channel (the real LEDs' white cores), at random ranges,
// attitudes and gaps between the ring's edge and the lights' circle.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>

#include "dockbench/lights/detect.h"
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
// name; its stated sigma still covers both to within a factor 1.5 at each
// range. Measured, clear water (keyed at 2.5-7 m, windowed at 10 m): bias
// 0.0040 / 0.0041 / 0.0055 / 0.0009 px; coastal 0.0014 / 0.0012 / 0.0024 /
// 0.0019; 0.0027-0.0060 in both before the renderer blurred its discs
// before sampling them (docs/lights.md, "The renderer's blur"), which
// needed 16 x 16 points at a disc's edge where 4 x 4 now do.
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
      EXPECT_LT(noise, error) << water << " " << range_mm;
      EXPECT_GT(stated / error, 0.75) << water << " " << range_mm;
      EXPECT_LT(stated / error, 1.5) << water << " " << range_mm;
    }
}
}  // namespace
}  // namespace dockbench::lights
