// Light detection, correspondence and the renderer, on rendered frames with
// known truth. Tolerances are stated where they are set.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "dockbench/groundtest/robustness.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/lights/frame.h"
#include "dockbench/navigation/survey.h"
#include "dockbench/pose/synthetic.h"
#include "dockbench/render/render.h"
#include "dockbench/render/trajectory.h"
#include "drawn_lights.h"
#include "fixtures.h"
#include "pipeline.h"
#include "test_random.h"

namespace dockbench::lights {
namespace {

using test_fixtures::DrawBlueLed;
using test_fixtures::FixtureCamera;
using test_fixtures::FixtureLayout;
using test_fixtures::FrontPose;
using test_fixtures::RunPipeline;

TEST(Threshold, BrightSpotOnGradientIsForegroundAndBackgroundIsNot) {
  cv::Mat img(200, 300, CV_8U);
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c)
      img.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(20 + c / 10);
  cv::circle(img, cv::Point(150, 100), 5, cv::Scalar(200), -1);
  const BackgroundStats bg = EstimateBackground(img);
  const cv::Mat mask = BradleyRothThreshold(img, ThresholdOptions{}, bg);
  EXPECT_EQ(mask.at<std::uint8_t>(100, 150), 255);
  EXPECT_EQ(cv::countNonZero(mask), cv::countNonZero(img > 100));  // exactly the spot
}

// An 8-bit channel's statistics are counted in a histogram, a 16-bit one's
// sorted: the same pixel values give the same median, sigma and threshold
// mask either way, on frames of every size the detector samples differently
// (a step of 4 below a megapixel, 8 above; tiles of a few samples).
TEST(Threshold, AnEightBitChannelHasTheSameStatisticsAsTheSameValuesInSixteen) {
  auto rng = test_random::TestRng();
  for (const cv::Size size : {cv::Size(720, 576), cv::Size(1280, 960), cv::Size(37, 41),
                              cv::Size(3, 2), cv::Size(1400, 1000)}) {
    cv::Mat img(size, CV_8U);
    cv::theRNG().state = rng();
    cv::randn(img, cv::Scalar(40), cv::Scalar(9));
    // A brighter half and lights, so the tiles' floors differ from the frame's.
    img(cv::Rect(0, 0, size.width / 2, size.height)) += cv::Scalar(60);
    for (int i = 0; i < 6; ++i)
      cv::circle(img,
                 cv::Point(static_cast<int>(rng() % size.width),
                           static_cast<int>(rng() % size.height)),
                 3, cv::Scalar(250), -1);
    cv::Mat wide;
    img.convertTo(wide, CV_16U);
    const BackgroundStats a = EstimateBackground(img), b = EstimateBackground(wide);
    EXPECT_EQ(a.median, b.median) << size;
    EXPECT_EQ(a.sigma, b.sigma) << size;
    EXPECT_EQ(EstimatePixelNoise(img), EstimatePixelNoise(wide)) << size;
    EXPECT_EQ(cv::countNonZero(BradleyRothThreshold(img, ThresholdOptions{}, a) !=
                               BradleyRothThreshold(wide, ThresholdOptions{}, b)),
              0)
        << size;
  }
}

// The pixel noise is the pixels' own, not the scene's spread: over a frame
// whose level runs across 120 counts (the frame's spread tens of counts),
// Gaussian noise of 0.5-4 counts rounded to whole counts (its variance gains
// 1/12 but at 0.5, where the rounding is not yet quite random: 1.3 % less)
// is measured within 2 % from the neighbouring pixels' differences.
TEST(Threshold, ThePixelNoiseIsThePixelsNotTheScenes) {
  auto rng = test_random::TestRng();
  for (const double noise : {0.5, 0.7, 1.0, 1.5, 2.0, 4.0}) {
    cv::Mat level(576, 720, CV_32F);
    for (int r = 0; r < level.rows; ++r)
      for (int c = 0; c < level.cols; ++c)
        level.at<float>(r, c) = static_cast<float>(40.0 + 0.1 * c + 0.08 * r);
    cv::Mat grain(level.size(), CV_32F);
    cv::theRNG().state = rng();
    cv::randn(grain, cv::Scalar(0), cv::Scalar(noise));
    cv::Mat img;
    cv::Mat(level + grain).convertTo(img, CV_8U);  // rounds to whole counts
    const double truth = std::sqrt(noise * noise + 1.0 / 12.0);
    // The absolute median of whole differences erred -11 % at 0.5 counts,
    // +5 % at 0.7 and +4 % at 1.
    std::printf("pixel noise %.1f: estimated / truth %.4f\n", noise,
                EstimatePixelNoise(img) / truth);
    EXPECT_NEAR(EstimatePixelNoise(img) / truth, 1.0, 0.02) << noise;
    // The spread is the scene's.
    EXPECT_GT(EstimateBackground(img).sigma, 5.0 * truth) << noise;
  }
}

// A sensor's noise grows with its signal: the pixel noise is measured at
// the mean level of the pixels it was measured on, which its caller needs to
// tell a pixel's read noise from its shot noise. Water at 20 counts on the
// left half, 60 on the right, read noise 1 count and shot noise 0.0255 count^2
// per count (the renderer's 0.004 and 0.01 of full scale): the noise is the
// frame's mean variance, the level the frame's mean.
TEST(Threshold, ThePixelNoiseSaysTheLevelItWasMeasuredOn) {
  std::mt19937 rng(5);
  std::normal_distribution<double> unit(0.0, 1.0);
  cv::Mat img(576, 720, CV_8U);
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      const double level = c < img.cols / 2 ? 20.0 : 60.0;
      img.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(
          level + std::sqrt(1.0 + 0.0255 * level) * unit(rng));
    }
  const PixelNoiseEstimate noise = MeasurePixelNoise(img);
  const double truth = std::sqrt(1.0 + 0.0255 * 40.0 + 1.0 / 12.0);
  std::printf("pixel noise %.4f (truth %.4f) at level %.2f\n", noise.sigma, truth,
              noise.level);
  EXPECT_NEAR(noise.sigma / truth, 1.0, 0.02);
  EXPECT_NEAR(noise.level, 40.0, 0.5);
  EXPECT_EQ(noise.sigma, EstimatePixelNoise(img));
  EXPECT_EQ(MeasurePixelNoise(cv::Mat()).level, 0.0);
}

// A bright patch over 60 % of the frame (sunlit sand, a lit hull) lifts the
// frame's background median to the patch's level: with the frame's floor
// alone every dim light in the dark part is below it. The local floor finds
// them, and stays the frame's wherever the neighbourhood is as bright.
TEST(Threshold, ALocalFloorFindsDimLightsBesideABrightPatch) {
  cv::Mat img(480, 640, CV_8U);
  cv::randn(img, cv::Scalar(12), cv::Scalar(2));
  cv::Mat patch = img(cv::Rect(0, 192, 640, 288));
  cv::randn(patch, cv::Scalar(150), cv::Scalar(2));
  const std::vector<cv::Point> lights = {{100, 60}, {320, 90}, {540, 50}, {220, 140}};
  for (const auto& p : lights) cv::circle(img, p, 4, cv::Scalar(70), -1);
  const BackgroundStats bg = EstimateBackground(img);
  ASSERT_GT(bg.median, 140.0);  // the patch decides the frame's statistics
  ThresholdOptions frame_only;
  frame_only.local_floor = false;
  const cv::Mat global = BradleyRothThreshold(img, frame_only, bg);
  const cv::Mat local = BradleyRothThreshold(img, ThresholdOptions{}, bg);
  for (const auto& p : lights) {
    EXPECT_EQ(global.at<std::uint8_t>(p), 0) << p;  // today's floor hides it
    EXPECT_EQ(local.at<std::uint8_t>(p), 255) << p;
  }
  // No blob in the dark part but the lights: a stray noise pixel or two
  // (the robust sigma of 8-bit noise of 2 counts is underestimated by its
  // quantisation), never two together, which the detector's smallest blob is.
  cv::Mat dark_mask = local(cv::Rect(0, 0, 640, 180)).clone();
  for (const auto& p : lights) cv::circle(dark_mask, p, 6, cv::Scalar(0), -1);
  EXPECT_LE(cv::countNonZero(dark_mask), 5);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(dark_mask, labels, stats, centroids, 8);
  for (int i = 1; i < n; ++i) EXPECT_LT(stats.at<int>(i, cv::CC_STAT_AREA), 2);
  // The floor is never above the frame's: in the dark part it is the dark
  // level plus the frame's six sigmas (the tiles' own noise is not trusted
  // below the frame's), inside the patch the frame's.
  cv::Mat floor;
  LocalFloor(img, ThresholdOptions{}, bg, &floor);
  const double frame_floor = std::floor(bg.median + 6.0 * bg.sigma);
  double lowest, highest;
  cv::minMaxLoc(floor, &lowest, &highest);
  EXPECT_LE(highest, frame_floor);
  EXPECT_LE(lowest, std::floor(13.0 + 6.0 * bg.sigma));
  EXPECT_EQ(floor.at<std::uint8_t>(400, 320), frame_floor);
  // Without it, the floor is the frame's everywhere.
  LocalFloor(img, frame_only, bg, &floor);
  cv::minMaxLoc(floor, &lowest, &highest);
  EXPECT_EQ(lowest, frame_floor);
  EXPECT_EQ(highest, frame_floor);
}

// Centroids against the true projections: sub-pixel, and the detector's own
// sigma (what the covariance uses) within a factor 3 of the measured error,
// or at its floor.
TEST(Detect, CentroidsAreSubPixelAndTheirSigmaIsRealistic) {
  const CameraModel cam = FixtureCamera();
  const Layout layout = MakePaperStationLayout();
  for (double range : {3000.0, 8000.0, 15000.0}) {
    double sum_sq = 0.0, sum_sigma_sq = 0.0;
    int n = 0;
    for (int t = 0; t < 10; ++t) {
      render::RenderOptions o;
      o.seed = static_cast<std::uint64_t>(t + 1);
      const render::RenderedFrame f =
          render::RenderStation(cam, layout, FrontPose(range, 10.0 * t), o);
      const LightDetection d = DetectLights(f.image, DetectorOptions{});
      ASSERT_EQ(d.status, DetectionStatus::kOk);
      ASSERT_EQ(d.blobs.size(), 8u) << "range " << range;
      for (const auto& l : f.lights) {
        double best = 1e9, sigma = 0.0;
        for (const auto& b : d.blobs)
          if ((b.centroid_px - l.pixel).norm() < best) {
            best = (b.centroid_px - l.pixel).norm();
            sigma = b.centroid_sigma_px;
          }
        sum_sq += best * best;
        sum_sigma_sq += 2.0 * sigma * sigma;  // per-axis sigma -> radial RMS
        ++n;
      }
    }
    const double rms = std::sqrt(sum_sq / n), predicted = std::sqrt(sum_sigma_sq / n);
    EXPECT_LT(rms, 0.1) << "range " << range;
    // Or at the floor: on renders whose discs are blurred before sampling
    // the centres at 3 and 8 m err by 0.008 and 0.006 px, a third and a
    // quarter of the default floor (0.02 px a axis).
    const double floored = std::sqrt(2.0) * DetectorOptions{}.centroid_sigma_floor_px;
    EXPECT_LT(predicted, std::max(3.0 * rms, 1.05 * floored))
        << "range " << range << " measured " << rms;
    EXPECT_GT(predicted / rms, 1.0 / 3.0) << "range " << range << " measured " << rms;
  }
}

// A far light's keyed core (the pixels within 20 % of its peak) is one to
// three pixels: the noise term saw no spread there and stated 0.02 px (the
// floor) for centres 0.3-0.7 px off, since the light is anywhere in those
// pixels. The pixel grid's term states them (lights/src/blob_photometry.cpp;
// docs/lights.md, "A centre's pixel grid"): the pool camera and station at
// 6-12 m in clear and coastal water, the error over the stated sigma per axis.
TEST(Detect, AFarLightsFewPixelCoreIsStatedAtWhatItsPixelsLeaveUnknown) {
  const CameraModel camera = test_fixtures::FixtureCamera("donn_pool_720x576");
  const Layout layout = FixtureLayout("donn_pool_station_drawing");
  // As `pose --colour-key auto` detects them: the key, and the threshold
  // where the key finds none (coastal water's far lights are no longer blue).
  DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  keyed.colour_key.fall_back_to_threshold = true;
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double sum_z2 = 0.0;
  int n = 0, within = 0, few_pixel = 0;
  for (const char* water : {"clear", "coastal"})
    for (int i = 0; i < 24; ++i) {
      render::RenderOptions o;
      o.water = *render::WaterTypeByName(water);
      o.seed = 500 + i;
      Rigid3d pose = FrontPose(6000.0 + 6000.0 * unit(rng), 360.0 * unit(rng));
      pose.translation.x() += 400.0 * unit(rng) - 200.0;
      pose.translation.y() += 400.0 * unit(rng) - 200.0;
      const render::RenderedFrame f = render::RenderStation(camera, layout, pose, o);
      const LightDetection d = DetectLights(f.image, keyed);
      for (const render::RenderedLight& l : f.lights) {
        if (!l.visible()) continue;
        const Blob* nearest = test_fixtures::NearestBlob(d.blobs, l.pixel);
        if (!nearest || (nearest->centroid_px - l.pixel).norm() > 3.0) continue;
        const Eigen::Vector2d z =
            (nearest->centroid_px - l.pixel) / nearest->centroid_sigma_px;
        sum_z2 += z.squaredNorm();
        within += (std::abs(z.x()) <= 1.0) + (std::abs(z.y()) <= 1.0);
        few_pixel += nearest->area_px <= 4;
        n += 2;
      }
    }
  ASSERT_GT(n, 600);
  EXPECT_GT(few_pixel, 20);  // the case is in the sample
  const double rms_z = std::sqrt(sum_z2 / n);
  std::printf(
      "far lights: %d axes, error / stated sigma RMS %.2f, within 1 sigma %.1f %%\n", n,
      rms_z, 100.0 * within / n);
  EXPECT_GT(rms_z, 0.6);
  EXPECT_LT(rms_z, 1.5);
  EXPECT_GT(static_cast<double>(within) / n, 0.55);
}

// The centroid of an unkeyed light's thresholded pixels and a rim above
// three sigma has an edge that moves with the light's place on the pixel
// grid: a bias as large as the noise at 6-12 m. The windowed centroid
// (lights/src/windowed_centroid.h) has no edge. The pool camera and
// station at 6-12 m, each pose rendered twice with other seeds (the noise is
// the scatter between the two, the bias what the error has beyond it), the
// threshold's detection; per axis.
TEST(Detect, AnUnkeyedLightsCentreHasNoBiasOfItsThresholdsEdge) {
  const CameraModel camera = test_fixtures::FixtureCamera("donn_pool_720x576");
  const Layout layout = FixtureLayout("donn_pool_station_drawing");
  // The noise model alone: the renderer's shot noise told, no floor.
  DetectorOptions threshold;
  threshold.centroid_sigma_floor_px = 0.0;
  threshold.shot_noise = render::RenderOptions{}.shot_noise;
  for (const char* water : {"clear", "coastal"}) {
    test_fixtures::SeedPairErrors errors;
    for (int i = 0; i < 20; ++i) {
      render::RenderOptions o;
      o.water = *render::WaterTypeByName(water);
      o.seed = 700 + i;
      const Rigid3d pose = FrontPose(6000.0 + 300.0 * i, 11.0 * i);
      const render::RenderedFrame f = render::RenderStation(camera, layout, pose, o);
      o.seed = 7000 + i;
      const render::RenderedFrame g = render::RenderStation(camera, layout, pose, o);
      errors.Add(f, DetectLights(f.image, threshold), DetectLights(g.image, threshold));
    }
    ASSERT_GT(errors.n, 200) << water;
    const double error = errors.Error(), bias = errors.Bias(), stated = errors.Stated();
    std::printf(
        "%s water, 6-12 m, unkeyed: error RMS per axis %.4f px, its noise %.4f, its "
        "bias %.4f, stated %.4f\n",
        water, error, errors.Noise(), bias, stated);
    // With the thresholded centroid: bias 0.0128 px in clear water (noise
    // 0.0113), 0.0321 in coastal (0.0448); windowed 0.0042 and 0.0046, most
    // of it the renderer's until it blurred its discs before sampling them
    // (render/src/blurred_disc.h): since, none measurable (0.0000 in both).
    EXPECT_LT(bias, 0.002) << water;
    // The sigma states the error: 1.00 clear, 0.97 coastal, each plane's shot
    // noise at its weight's square and the water's own at its level by the
    // light (before 2026-12-25 the shot noise at the weight stood for the
    // renderer's bias: 0.97, 1.02).
    EXPECT_GT(stated / error, 0.9) << water;
    EXPECT_LT(stated / error, 1.1) << water;
  }
}

// A pure blue LED's weakest channel is flat: the keyed centroid of its top
// fifth is that channel's noise. The excess over the weakest channel, the
// light itself, refines it (RefineByExcess, docs/lights.md). Renders of the
// pool camera and station at 3-9 m in clear water, at any roll (base: the
// rest of the render's options); the centre error and stated sigma of each
// whole light nearest its truth.
struct CentreError {
  double error_px = 0.0, sigma_px = 0.0;
};
std::vector<CentreError> PureColourCentreErrors(int frames, unsigned pose_seed,
                                                int render_seed,
                                                const render::RenderOptions& base = {},
                                                DetectorOptions keyed = {},
                                                double near_mm = 3000.0,
                                                double far_mm = 9000.0) {
  const CameraModel camera = test_fixtures::FixtureCamera("donn_pool_720x576");
  const Layout layout = FixtureLayout("donn_pool_station_drawing");
  keyed.colour_key.colour = "blue";
  std::mt19937 rng(pose_seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<CentreError> errors;
  for (int i = 0; i < frames; ++i) {
    render::RenderOptions o = base;
    o.seed = render_seed + i;
    const Rigid3d pose =
        FrontPose(near_mm + (far_mm - near_mm) * unit(rng), 360.0 * unit(rng));
    const render::RenderedFrame f = render::RenderStation(camera, layout, pose, o);
    const LightDetection d = DetectLights(f.image, keyed);
    for (const render::RenderedLight& l : f.lights) {
      if (!l.visible()) continue;
      const Blob* nearest = test_fixtures::NearestBlob(d.blobs, l.pixel);
      if (!nearest || nearest->border_cut ||
          (nearest->centroid_px - l.pixel).norm() > 5.0)
        continue;
      errors.push_back(
          {(nearest->centroid_px - l.pixel).norm(), nearest->centroid_sigma_px});
    }
  }
  return errors;
}

// The keyed centroid was 0.34-0.39 px off at 3-9 m; refined, RMS below 0.15.
TEST(Detect, APureColourLightIsCentredByItsColoursExcess) {
  const std::vector<CentreError> errors = PureColourCentreErrors(16, 20261225, 700);
  ASSERT_GT(errors.size(), 75u);
  double sum_e2 = 0.0;
  for (const CentreError& e : errors) sum_e2 += e.error_px * e.error_px;
  const double rms = std::sqrt(sum_e2 / (2.0 * errors.size()));  // per axis
  std::printf("pure-colour lights, 3-9 m: %zu lights, RMS %.3f px per axis\n",
              errors.size(), rms);
  EXPECT_LT(rms, 0.15);
}

// A keyed detection's excess noise is its two channels' pixel noise, not the
// frame's spread, which counts the background's gradient. The truth: two
// renders of one pose that differ only in the noise's seed, each channel's
// difference over the water (the light's plane, blue, and the weakest of
// the other two) over sqrt(2): 1.62, 1.54, 1.53 counts at gradients of 0,
// 0.04 and 0.08 of full scale, where the frame's spread says 2.10, 2.10,
// 4.19.
TEST(Detect, TheExcessNoiseIsTheChannelsPixelsNotTheScenes) {
  const CameraModel camera = test_fixtures::FixtureCamera("donn_pool_720x576");
  const Layout layout = FixtureLayout("donn_pool_station_drawing");
  DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  for (double gradient : {0.0, 0.04, 0.08}) {
    render::RenderOptions o;
    o.background_gradient = gradient;
    const render::RenderedFrame a =
        render::RenderStation(camera, layout, FrontPose(6000.0), o);
    o.seed = 2;
    const render::RenderedFrame b =
        render::RenderStation(camera, layout, FrontPose(6000.0), o);
    const LightDetection d = DetectLights(a.image, keyed);
    ASSERT_TRUE(d.colour_keyed);
    // Each pair's planes, as float: the light's (blue) and the weakest other.
    const auto planes = [](const cv::Mat& image) {
      std::vector<cv::Mat> p;
      cv::split(image, p);
      cv::Mat blue, weakest;
      p[0].convertTo(blue, CV_32F);
      cv::min(p[1], p[2], weakest);
      weakest.convertTo(weakest, CV_32F);
      return std::pair{blue, weakest};
    };
    const auto [blue_a, weakest_a] = planes(a.image);
    const auto [blue_b, weakest_b] = planes(b.image);
    // The water: well away from every light, and no pixel clipped at 0 in
    // either render (it has no noise; the estimate leaves such pairs out).
    cv::Mat water(a.image.size(), CV_8U, cv::Scalar(255));
    for (const render::RenderedLight& l : a.lights)
      cv::circle(water, cv::Point(l.pixel.x(), l.pixel.y()), 25, cv::Scalar(0), -1);
    for (const cv::Mat& p : {blue_a, blue_b, weakest_a, weakest_b})
      water.setTo(cv::Scalar(0), p <= 0.0f);
    const auto noise = [&](const cv::Mat& x, const cv::Mat& y) {
      cv::Scalar mean, sd;
      cv::meanStdDev(x - y, mean, sd, water);
      return sd[0] / std::sqrt(2.0);
    };
    const double truth = std::hypot(noise(blue_a, blue_b), noise(weakest_a, weakest_b));
    std::printf(
        "gradient %.2f: excess noise %.3f, from the seeds' difference %.3f, from the "
        "frame's spread %.3f\n",
        gradient, d.excess_noise, truth, std::sqrt(2.0) * d.background.sigma);
    EXPECT_NEAR(d.excess_noise, truth, 0.06 * truth) << gradient;
  }
}

// The excess centre's sigma weighs each of its two channels by its pixels'
// noise, not the frame's spread, which counts the scene (1.48 counts on
// these renders where the pixels have 1.05-1.16): with the frame's, the
// stated sigma was 1.33 times the error per axis. The renderer's shot noise
// told and no floor (the noise model alone).
TEST(Detect, APureColourLightsExcessCentroidIsStatedAtItsError) {
  render::RenderOptions o;
  DetectorOptions keyed;
  keyed.centroid_sigma_floor_px = 0.0;
  keyed.shot_noise = o.shot_noise;
  const std::vector<CentreError> errors =
      PureColourCentreErrors(40, 20261227, 1100, o, keyed, 4000.0, 8000.0);
  ASSERT_GT(errors.size(), 250u);
  double sum_e2 = 0.0, sum_s2 = 0.0;
  for (const CentreError& e : errors) {
    sum_e2 += e.error_px * e.error_px / 2.0;  // per axis
    sum_s2 += e.sigma_px * e.sigma_px;
  }
  const double ratio = std::sqrt(sum_s2 / sum_e2);
  std::printf(
      "pure-colour lights, 3-9 m: %zu lights, stated over error RMS per axis %.3f\n",
      errors.size(), ratio);
  // Measured 0.99 since the excess is taken again through a window, its
  // clipped pixels noiseless and its clipped core's grid stated
  // (docs/lights.md, "A pure colour's window"); 1.25 (1.30 in the
  // sanitizers' build) with the thresholded excess centroid's pixel-grid
  // term, fitted on renders whose disc edges aliased.
  EXPECT_GT(ratio, 0.85);
  EXPECT_LT(ratio, 1.2);
}

// The weakest channel's noisiest pixel may lie anywhere in the blob: about
// one light in 300 had its keyed centroid 1.5-1.9 px off, beyond the 1.5 px
// the excess was allowed to move it, and kept it (stated at 0.29 px: one
// pixel's grid). Such a light is 5 sigma off in the pose or lost to the
// matcher. Of these 922 lights the old reach kept one, 1.53 px off; all
// are within 0.08 px now.
TEST(Detect, APureColourLightIsNeverCentredOnItsWeakestChannelsNoise) {
  const std::vector<CentreError> errors = PureColourCentreErrors(120, 20261226, 900);
  ASSERT_GT(errors.size(), 900u);
  double worst = 0.0;
  int off = 0;
  for (const CentreError& e : errors) {
    worst = std::max(worst, e.error_px);
    off += e.error_px > 0.5;
  }
  std::printf("pure-colour lights, 3-9 m: %zu lights, worst %.3f px, %d beyond 0.5 px\n",
              errors.size(), worst, off);
  EXPECT_LT(worst, 0.5);
}

// Beside a white ring 30 mm inside the lights (the funnel's rim, whitened
// where the sensor clips), the weakest channel's brightest pixel is the
// rim's, at the blob's edge: 83 of 1800 lights of a rendered approach
// (3-10 m) kept that pixel as their centre, 1.5-4 px off and stated at
// 0.29 px (7 sigma), where the excess centroid was within 0.01 px of the
// truth but beyond a reach of the blob's radius; 6 of these 446. The reach
// is its radius and a pixel: none is stated 5 times finer than its error.
TEST(Detect, APureColourLightBesideTheRimIsNotCentredOnTheRimsPixel) {
  render::RenderOptions rim;
  rim.saturation_spill = 0.5;
  rim.rim.outer_radius_mm = 1031.0;
  rim.rim.inner_radius_mm = 761.0;
  const std::vector<CentreError> errors = PureColourCentreErrors(60, 20261227, 1100, rim);
  ASSERT_GT(errors.size(), 400u);
  int understated = 0;
  for (const CentreError& e : errors) understated += e.error_px > 5.0 * e.sigma_px;
  std::printf(
      "pure-colour lights beside the rim, 3-9 m: %zu lights, %d off by over 5 sigma\n",
      errors.size(), understated);
  EXPECT_EQ(understated, 0);
}

TEST(Detect, SixteenBitGivesTheSameCentroids) {
  const CameraModel cam = FixtureCamera();
  render::RenderOptions o;
  const render::RenderedFrame f8 =
      render::RenderStation(cam, MakePaperStationLayout(), FrontPose(6000), o);
  o.bit_depth = 16;
  const render::RenderedFrame f16 =
      render::RenderStation(cam, MakePaperStationLayout(), FrontPose(6000), o);
  const LightDetection d8 = DetectLights(f8.image, DetectorOptions{});
  const LightDetection d16 = DetectLights(f16.image, DetectorOptions{});
  ASSERT_EQ(d8.blobs.size(), 8u);
  ASSERT_EQ(d16.blobs.size(), 8u);
  for (const auto& b : d16.blobs) {
    double best = 1e9;
    for (const auto& c : d8.blobs)
      best = std::min(best, (b.centroid_px - c.centroid_px).norm());
    EXPECT_LT(best, 0.05);
  }
}

TEST(Detect, BadImagesGiveAStatusNotACrash) {
  DetectorOptions o;
  EXPECT_EQ(DetectLights(cv::Mat(), o).status, DetectionStatus::kInvalidImage);
  EXPECT_EQ(DetectLights(cv::Mat(10, 10, CV_32F, cv::Scalar(0)), o).status,
            DetectionStatus::kInvalidImage);
  EXPECT_EQ(DetectLights(cv::Mat(10, 10, CV_8UC2, cv::Scalar(0)), o).status,
            DetectionStatus::kInvalidImage);
  EXPECT_EQ(DetectLights(cv::Mat(100, 100, CV_8U, cv::Scalar(0)), o).status,
            DetectionStatus::kNoLights);
  EXPECT_EQ(DetectLights(cv::Mat(100, 100, CV_8U, cv::Scalar(255)), o).status,
            DetectionStatus::kSaturated);
  EXPECT_EQ(DetectLights(cv::Mat(100, 100, CV_16U, cv::Scalar(65535)), o).status,
            DetectionStatus::kSaturated);
  o.roi = cv::Rect(50, 50, 100, 10);
  const LightDetection d = DetectLights(cv::Mat(100, 100, CV_8U, cv::Scalar(0)), o);
  EXPECT_EQ(d.status, DetectionStatus::kInvalidRoi);
  EXPECT_NE(d.message.find("not inside"), std::string::npos);
  o.roi = cv::Rect();
  o.min_area_px = 0;
  EXPECT_EQ(DetectLights(cv::Mat(100, 100, CV_8U, cv::Scalar(0)), o).status,
            DetectionStatus::kInvalidOptions);
}

TEST(Detect, RoiLimitsTheSearchAndKeepsImageCoordinates) {
  const CameraModel cam = FixtureCamera();
  const render::RenderedFrame f = render::RenderStation(
      cam, MakePaperStationLayout(), FrontPose(5000), render::RenderOptions{});
  DetectorOptions o;
  o.roi = cv::Rect(0, 0, 640 + 140, 960);  // the right-most light (0) is outside
  const LightDetection d = DetectLights(f.image, o);
  ASSERT_EQ(d.status, DetectionStatus::kOk);
  EXPECT_EQ(d.blobs.size(), 7u);
  for (const auto& b : d.blobs) {
    double best = 1e9;
    for (const auto& l : f.lights)
      best = std::min(best, (b.centroid_px - l.pixel).norm());
    EXPECT_LT(best, 0.2);
  }
}

TEST(Detect, AFragmentedLightIsMergedBack) {
  const CameraModel cam = FixtureCamera();
  const render::RenderedFrame f = render::RenderStation(
      cam, MakePaperStationLayout(), FrontPose(2000), render::RenderOptions{});
  cv::Mat cut = f.image.clone();
  const cv::Point c(cvRound(f.lights[0].pixel.x()), cvRound(f.lights[0].pixel.y()));
  cv::line(cut, c + cv::Point(0, -40), c + cv::Point(0, 40), cv::Scalar::all(0),
           2);  // a strut in front
  DetectorOptions o;
  o.merge = MergeMethod::kNone;
  EXPECT_EQ(DetectLights(cut, o).blobs.size(), 9u);
  o.merge = MergeMethod::kDistance;
  EXPECT_EQ(DetectLights(cut, o).blobs.size(), 8u);
  o.merge = MergeMethod::kKMeans;
  o.expected_lights = 8;
  EXPECT_EQ(DetectLights(cut, o).blobs.size(), 8u);
}

// The command line's --merge kmeans gives no light count: the pipeline takes
// the layout's (it refused every frame before, "needs expected_lights >= 1").
TEST(Detect, KMeansMergingInThePipelineExpectsTheLayoutsLights) {
  const CameraModel cam = FixtureCamera();
  const Layout layout = MakePaperStationLayout();
  const render::RenderedFrame f =
      render::RenderStation(cam, layout, FrontPose(2000), render::RenderOptions{});
  cv::Mat cut = f.image.clone();
  const cv::Point c(cvRound(f.lights[0].pixel.x()), cvRound(f.lights[0].pixel.y()));
  cv::line(cut, c + cv::Point(0, -40), c + cv::Point(0, 40), cv::Scalar::all(0), 2);
  FramePipelineOptions o;
  o.detector.merge = MergeMethod::kKMeans;
  std::string error;
  auto pipeline = FramePipeline::Create(cam, layout, o, &error);
  ASSERT_TRUE(pipeline) << error;
  EXPECT_EQ(pipeline->Process(cut).detection.blobs.size(), 8u);
}

// A pure-blue light (a render's LED: no white core) of Gaussian width 6 px
// added to the image; where it clips, a little spills into green and red
// (the renderer's saturation spill), which the key's core weighs.
void AddPureBlueLight(cv::Mat* image, const Eigen::Vector2d& c, double amplitude) {
  for (int r = 0; r < image->rows; ++r)
    for (int col = 0; col < image->cols; ++col) {
      const double t =
          std::exp(-(Eigen::Vector2d(col, r) - c).squaredNorm() / (2.0 * 36.0));
      auto& p = image->at<cv::Vec3b>(r, col);
      p[0] = cv::saturate_cast<std::uint8_t>(p[0] + amplitude * t);
      if (amplitude > 200.0)
        for (int ch = 1; ch < 3; ++ch)
          p[ch] = cv::saturate_cast<std::uint8_t>(p[ch] + 60.0 * t * t * t);
    }
}

// --colour-key auto on pure-blue lights as they near: the brightest crosses
// the key's 90 % level in its middle first, so the key finds one light, or
// a fragment of it, where the threshold finds all seven. The threshold's
// lights stand (the tracking renders' coastal swell reached contact 400 mm
// off on such fragments); the key named by the user keeps its one.
TEST(Detect, AutoKeyGivesWayToTheThresholdThatFindsEveryKeyedLightAndMore) {
  cv::Mat image(240, 400, CV_8UC3, cv::Scalar(80, 100, 105));
  std::vector<Eigen::Vector2d> lights;
  for (int i = 0; i < 7; ++i) {
    lights.emplace_back(40.3 + 52.0 * i, 120.0 + 30.0 * std::sin(i));
    AddPureBlueLight(&image, lights.back(), i == 3 ? 260.0 : 130.0);  // only 3 keys
  }
  DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  const LightDetection named = DetectLights(image, keyed);
  ASSERT_EQ(named.status, DetectionStatus::kOk) << named.message;
  EXPECT_TRUE(named.colour_keyed);
  ASSERT_GE(named.blobs.size(), 1u)
      << (named.rejected.empty() ? "" : named.rejected[0].reason);
  EXPECT_LT(named.blobs.size(), 4u);
  DetectorOptions automatic = keyed;
  automatic.colour_key.fall_back_to_threshold = true;
  const LightDetection d = DetectLights(image, automatic);
  ASSERT_EQ(d.status, DetectionStatus::kOk) << d.message;
  EXPECT_FALSE(d.colour_keyed);
  ASSERT_EQ(d.blobs.size(), lights.size());
  for (const auto& c : lights) {
    const Blob* b = test_fixtures::NearestBlob(d.blobs, c);
    EXPECT_LT((b->centroid_px - c).norm(), 0.3) << c.transpose();
  }
}

// Three pure-blue lights the key finds whole, fewer than a pose needs, one
// beside a white bar that the threshold merges it into, and white squares
// the threshold takes for more lights: the threshold does not find every
// keyed light, so the key stands. (White-cored LEDs, the footage's, key
// whole and are not detected twice.)
TEST(Detect, AutoKeyStandsWhereTheThresholdMissesAKeyedLight) {
  cv::Mat image(240, 400, CV_8UC3, cv::Scalar(80, 100, 105));
  cv::rectangle(image, cv::Rect(150, 40, 12, 160), cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(image, cv::Rect(300, 30, 20, 20), cv::Scalar(250, 250, 250), cv::FILLED);
  cv::rectangle(image, cv::Rect(330, 180, 18, 18), cv::Scalar(250, 250, 250), cv::FILLED);
  const std::vector<Eigen::Vector2d> lights = {
      {60.4, 100.2}, {164.1, 120.6}, {250.3, 80.8}};
  for (const auto& c : lights) AddPureBlueLight(&image, c, 300.0);
  DetectorOptions automatic;
  automatic.colour_key.colour = "blue";
  automatic.colour_key.fall_back_to_threshold = true;
  const LightDetection d = DetectLights(image, automatic);
  ASSERT_EQ(d.status, DetectionStatus::kOk) << d.message;
  EXPECT_TRUE(d.colour_keyed);
  ASSERT_EQ(d.blobs.size(), lights.size());
  const LightDetection plain = DetectLights(image, DetectorOptions{});
  EXPECT_GT(plain.blobs.size(), lights.size());  // the threshold's bar and squares
  EXPECT_GT((test_fixtures::NearestBlob(plain.blobs, lights[1])->centroid_px - lights[1])
                .norm(),
            2.0);  // merged into the bar
}

TEST(Detect, AColourKeyFindsBlueLedsBesideASaturatedWhiteFunnel) {
  cv::Mat image(300, 420, CV_8UC3,
                cv::Scalar(80, 100, 105));  // green pool water (B, G, R)
  cv::Mat noise(image.size(), CV_8UC3);
  cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(6));
  image += noise;
  // The funnel: a saturated white disc inside a dimmer cyan annulus.
  cv::circle(image, cv::Point(230, 170), 90, cv::Scalar(200, 170, 110), cv::FILLED,
             cv::LINE_AA);
  cv::circle(image, cv::Point(230, 170), 35, cv::Scalar(255, 255, 255), cv::FILLED,
             cv::LINE_AA);
  const std::vector<Eigen::Vector2d> leds = {
      {60.3, 70.6}, {150.7, 40.2}, {330.4, 60.8}, {325.2, 170.1}};
  for (const auto& c : leds) DrawBlueLed(&image, c, 6.0);
  const Eigen::Vector2d at_border(2.0, 250.0);
  DrawBlueLed(&image, at_border, 6.0);

  auto nearest = [](const LightDetection& d, const Eigen::Vector2d& p) {
    const Blob* best = nullptr;
    for (const auto& b : d.blobs)
      if (!best || (b.centroid_px - p).norm() < (best->centroid_px - p).norm()) best = &b;
    return best;
  };
  // The adaptive threshold takes the white disc for a light: that is what the key is for.
  const LightDetection plain = DetectLights(image, DetectorOptions{});
  ASSERT_EQ(plain.status, DetectionStatus::kOk);
  ASSERT_NE(nearest(plain, {230, 170}), nullptr);
  EXPECT_LT((nearest(plain, {230, 170})->centroid_px - Eigen::Vector2d(230, 170)).norm(),
            20.0);

  DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  const LightDetection d = DetectLights(image, keyed);
  ASSERT_EQ(d.status, DetectionStatus::kOk) << d.message;
  EXPECT_TRUE(d.colour_keyed);
  ASSERT_EQ(d.blobs.size(), leds.size() + 1);
  // Symmetric LEDs on flat water: the centre to 0.05 px (0.02 measured); the
  // one on the edge of the funnel's cyan annulus to 0.4 px (0.24 measured;
  // weighed in the light's own channel, it was 4.3 px off).
  for (std::size_t i = 0; i < leds.size(); ++i) {
    const Blob* b = nearest(d, leds[i]);
    const double tolerance = i == 3 ? 0.4 : 0.05;
    EXPECT_LT((b->centroid_px - leds[i]).norm(), tolerance) << "LED " << i;
    EXPECT_FALSE(b->border_cut);
  }
  const Blob* cut = nearest(d, at_border);
  EXPECT_TRUE(cut->border_cut);
  EXPECT_GE(cut->centroid_sigma_px, 0.25 * std::sqrt(cut->area_px / M_PI));
  // A gray image has no colour to key on: the adaptive threshold stands.
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  EXPECT_FALSE(DetectLights(gray, keyed).colour_keyed);
  keyed.colour_key.colour = "purple";
  EXPECT_EQ(DetectLights(image, keyed).status, DetectionStatus::kInvalidOptions);
}

TEST(Field, AFieldsCameraProjectsToItsRows) {
  const CameraModel cam = FixtureCamera();
  for (int parity : {0, 1}) {
    const CameraModel field = FieldCamera(cam, parity);
    EXPECT_EQ(field.height_px, cam.height_px / 2);
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d(300, -200, 4000), Eigen::Vector3d(-900, 700, 6000)}) {
      const auto full = Project(cam, p);
      const auto half = Project(field, p);
      ASSERT_TRUE(full && half);
      EXPECT_NEAR(half->x(), full->x(), 1e-9);
      EXPECT_NEAR(half->y(), (full->y() - parity) / 2.0, 1e-9);
    }
  }
  cv::Mat frame(5, 3, CV_8U);
  for (int r = 0; r < 5; ++r) frame.row(r).setTo(r);
  const cv::Mat even = ExtractField(frame, 0), odd = ExtractField(frame, 1);
  ASSERT_EQ(even.rows, 3);
  ASSERT_EQ(odd.rows, 2);
  EXPECT_EQ(even.at<std::uint8_t>(2, 1), 4);
  EXPECT_EQ(odd.at<std::uint8_t>(1, 0), 3);
}

// Analogue video's black band along an edge (11 columns on the pool
// footage) cuts a light as the image's edge does.
TEST(Detect, ALightReachingADeadBorderBandIsBorderCut) {
  cv::Mat image(200, 300, CV_8UC3, cv::Scalar(80, 100, 105));
  DrawBlueLed(&image, {18.0, 100.0}, 6.0);
  DrawBlueLed(&image, {150.0, 100.0}, 6.0);
  image.colRange(0, 11).setTo(cv::Scalar::all(0));
  DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  const LightDetection d = DetectLights(image, keyed);
  ASSERT_EQ(d.blobs.size(), 2u);
  for (const auto& b : d.blobs)
    EXPECT_EQ(b.border_cut, b.centroid_px.x() < 75.0) << b.centroid_px.transpose();
}

// A cyan-white patch of the pool funnel crosses the key by a few levels (B
// 245-254, R 190-200: B - R just over 20 % of full scale) and is as large as
// a small light: without a strongly coloured pixel it is no light.
TEST(Detect, ANearWhitePatchThatJustCrossesTheKeyIsNotALight) {
  cv::Mat image(200, 300, CV_8UC3, cv::Scalar(80, 100, 105));
  DrawBlueLed(&image, {80.0, 100.0}, 8.0);
  cv::rectangle(image, cv::Rect(200, 90, 20, 15), cv::Scalar(250, 245, 196), cv::FILLED);
  DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  keyed.colour_key.min_peak_excess = 0.0;  // the key alone takes it
  ASSERT_EQ(DetectLights(image, keyed).blobs.size(), 2u);
  keyed.colour_key = ColourKeyOptions{};
  keyed.colour_key.colour = "blue";
  const LightDetection d = DetectLights(image, keyed);
  ASSERT_EQ(d.blobs.size(), 1u);
  EXPECT_LT((d.blobs[0].centroid_px - Eigen::Vector2d(80.0, 100.0)).norm(), 0.1);
  bool patch_rejected = false;
  for (const auto& r : d.rejected)
    patch_rejected |= r.reason == "weakly coloured" &&
                      (r.blob.centroid_px - Eigen::Vector2d(209.5, 97.0)).norm() < 1.0;
  EXPECT_TRUE(patch_rejected);
  keyed.colour_key.min_peak_excess = 1.5;
  std::string error;
  EXPECT_FALSE(keyed.colour_key.Validate(&error));
  EXPECT_NE(error.find("min_peak_excess"), std::string::npos) << error;
}

// A keyed blob lying in something brighter than itself (a blue patch in a
// white panel, its weakest channel below the panel's) has no flux above its
// local background. It is rejected, and the rejection names where it is, in
// the image's pixels as every other rejection does (it used to carry the
// band's crop coordinates and no centroid).
TEST(Detect, ABlobWithNoFluxAboveItsBackgroundIsRejectedWhereItIs) {
  cv::Mat image(200, 300, CV_8UC3, cv::Scalar(30, 30, 30));
  cv::rectangle(image, cv::Rect(180, 100, 40, 40), cv::Scalar(250, 250, 250), cv::FILLED);
  cv::rectangle(image, cv::Rect(197, 117, 6, 6), cv::Scalar(255, 90, 90), cv::FILLED);
  DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  const LightDetection d = DetectLights(image, keyed);
  bool found = false;
  for (const auto& r : d.rejected) {
    if (r.reason != "no flux above the local background") continue;
    found = true;
    EXPECT_EQ(r.blob.bbox, cv::Rect(197, 117, 6, 6));
    EXPECT_LT((r.blob.centroid_px - Eigen::Vector2d(199.5, 119.5)).norm(), 1e-9);
  }
  EXPECT_TRUE(found) << d.rejected.size() << " rejected, " << d.blobs.size() << " blobs";
}

// A light whose centre lies beyond the image's edge shows a cap of its halo:
// elongated along the edge and, beside close lights, under the key's 5 % of
// the largest. It is kept (border-cut); a sliver of lit rim running into the
// edge is not.
TEST(Detect, ALightCutByTheEdgeBeyondItsCentreIsKeptAndARimSliverIsNot) {
  cv::Mat image(300, 400, CV_8UC3, cv::Scalar(80, 100, 105));
  DrawBlueLed(&image, {70.0, 80.0}, 25.0);    // a close light: the largest blob
  DrawBlueLed(&image, {160.0, 305.5}, 10.0);  // centre 6 px below the last row
  cv::rectangle(image, cv::Rect(250, 0, 6, 40), cv::Scalar(255, 200, 150), cv::FILLED);
  DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  const LightDetection d = DetectLights(image, keyed);
  ASSERT_EQ(d.status, DetectionStatus::kOk) << d.message;
  ASSERT_EQ(d.blobs.size(), 2u);
  const Blob& cap =
      d.blobs[0].centroid_px.y() > d.blobs[1].centroid_px.y() ? d.blobs[0] : d.blobs[1];
  EXPECT_TRUE(cap.border_cut);
  EXPECT_NEAR(cap.centroid_px.x(), 160.0, 0.5);  // along the edge: symmetric
  EXPECT_GT(cap.centroid_px.y(), 290.0);         // across: biased inwards, as it must be
  const int largest = std::max(d.blobs[0].area_px, d.blobs[1].area_px);
  EXPECT_LT(cap.area_px, keyed.colour_key.min_area_fraction * largest);
  bool sliver_rejected = false;
  for (const auto& r : d.rejected)
    sliver_rejected |=
        r.reason == "elongated" && std::abs(r.blob.centroid_px.x() - 252.5) < 1.0;
  EXPECT_TRUE(sliver_rejected);
}

// A light whose halo runs onto a bright rim keeps only part of its halo under
// the key: a U open towards the rim, whose strongly lit inner side is a
// shallow arc (rejected as elongated) and whose white core is no hole to
// fill. The core lies inside the U's convex hull and joins it; the rim runs
// out of the hull and stays out.
TEST(Detect, ALightWhoseHaloRunsOntoARimIsFoundByItsCoreInsideTheU) {
  cv::Mat image(200, 200, CV_8UC3, cv::Scalar(80, 100, 105));
  const Eigen::Vector2d centre(100.0, 100.0);
  DrawBlueLed(&image, centre, 10.0);  // keyed out to 14 px, white core 6.8 px
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      auto& p = image.at<cv::Vec3b>(r, c);
      const bool core = p[0] >= 230 && p[1] >= 230 && p[2] >= 230;
      if (r <= 89)
        p = cv::Vec3b(255, 255, 255);  // the rim, across the image
      else if (!core && r <= 107 && (Eigen::Vector2d(c, r) - centre).norm() < 11.0)
        p = cv::Vec3b(255, 210, 210);  // washed out: too white for the key, not a core
    }
  DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  const LightDetection d = DetectLights(image, keyed);
  ASSERT_EQ(d.status, DetectionStatus::kOk) << d.message;
  ASSERT_EQ(d.blobs.size(), 1u);
  EXPECT_LT((d.blobs[0].centroid_px - centre).norm(), 0.5) << d.blobs[0].centroid_px;
  EXPECT_LT(d.blobs[0].elongation, 1.5);
  EXPECT_GT(d.blobs[0].bbox.y, 89);  // the rim stayed out
}

TEST(Match, DistinguishedLightFixesTheAssignment) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  for (double range : {2000.0, 6000.0, 12000.0}) {
    const Rigid3d truth = FrontPose(range, 30.0);
    const render::RenderedFrame f =
        render::RenderStation(FixtureCamera(), layout, truth, render::RenderOptions{});
    const FrameResult r = RunPipeline(layout, f);
    ASSERT_EQ(r.status, FrameStatus::kOk) << r.message << " at " << range;
    const groundtest::FrameScore s = groundtest::ScoreFrame(f, truth, r);
    EXPECT_TRUE(s.correct) << range << " position error " << s.position_error_mm;
    EXPECT_LT(s.rotation_error_deg, 0.5);
    EXPECT_EQ(r.match.best.matched, 8);
  }
}

TEST(Match, SymmetricRingIsReportedAmbiguousAndAPriorResolvesIt) {
  const Layout layout = MakePaperStationLayout();
  const Rigid3d truth = FrontPose(5000, 10.0);
  const render::RenderedFrame f =
      render::RenderStation(FixtureCamera(), layout, truth, render::RenderOptions{});
  const FrameResult r = RunPipeline(layout, f);
  ASSERT_EQ(r.status, FrameStatus::kAmbiguous);
  EXPECT_TRUE(r.has_pose());  // a pose, but not ok(): which light is which is a guess
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.match.alternatives.size(), 7u);  // the other 7 rotations of the ring
  // The position does not depend on which light is which.
  EXPECT_LT((r.match.best.cam_from_station.translation - truth.translation).norm(), 5.0);
  FramePipelineOptions o;
  const auto ypr = YawPitchRollFromRotation(truth.rotation);
  o.match.attitude_prior = AttitudePrior{ypr.pitch_deg, ypr.roll_deg, 3.0};
  const FrameResult with_prior = RunPipeline(layout, f, o);
  ASSERT_EQ(with_prior.status, FrameStatus::kOk);
  EXPECT_TRUE(with_prior.ok());
  EXPECT_TRUE(groundtest::ScoreFrame(f, truth, with_prior).correct);
}

// The attitude prior checks the answer: a pose whose roll is far beyond it
// is no pose, however well its pixels fit (on the pool footage with a
// layout whose right assignment its gate refused, the 4-fold ring's
// relabelings at 90-180 deg of roll were given as `ok`: lights/src/
// attitude_check.h). Within 3.7 sigma along one axis the pose stands.
TEST(Match, APoseFarBeyondTheAttitudePriorIsNoPose) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  FramePipelineOptions o;
  o.match.attitude_prior = AttitudePrior{0.0, 0.0, 20.0};
  for (const double roll_deg : {40.0, 120.0}) {
    const Rigid3d truth = FrontPose(4000, roll_deg);
    const render::RenderedFrame f =
        render::RenderStation(FixtureCamera(), layout, truth, render::RenderOptions{});
    const FrameResult r = RunPipeline(layout, f, o);
    if (roll_deg < 74.0) {
      ASSERT_EQ(r.status, FrameStatus::kOk) << roll_deg << ": " << r.message;
      EXPECT_TRUE(groundtest::ScoreFrame(f, truth, r).correct) << roll_deg;
      continue;
    }
    EXPECT_FALSE(r.has_pose()) << roll_deg << ": " << r.status;
    EXPECT_EQ(r.status, FrameStatus::kNoConsistentAssignment) << r.message;
    EXPECT_NE(r.message.find("roll 120 deg, 6.01 sigma from the attitude prior"),
              std::string::npos)
        << r.message;
    // Without the prior the same frame is the station, turned.
    const FrameResult free = RunPipeline(layout, f);
    ASSERT_EQ(free.status, FrameStatus::kOk) << free.message;
    EXPECT_TRUE(groundtest::ScoreFrame(f, truth, free).correct);
  }
}

TEST(Match, ReflectionAndLampsAreRejectedAndNamed) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  const Rigid3d truth = MakeCamFromStation({5.0, -3.0, 2.0}, {200.0, 900.0, 9000.0});
  render::RenderOptions o;
  o.surface = render::WaterSurface{};
  o.surface->height_above_station_mm = 1500.0;
  o.random_lamps = 4;
  const render::RenderedFrame f =
      render::RenderStation(FixtureCamera(), layout, truth, o);
  for (const auto& m : f.reflections) ASSERT_TRUE(m.visible());
  const FrameResult r = RunPipeline(layout, f);
  ASSERT_EQ(r.status, FrameStatus::kOk) << r.message;
  EXPECT_TRUE(groundtest::ScoreFrame(f, truth, r).correct);
  int reflections = 0;
  for (const auto& u : r.match.unmatched)
    reflections += u.reason.rfind("reflection", 0) == 0;
  EXPECT_EQ(reflections, 8);
  EXPECT_GE(r.match.unmatched.size(),
            8u + 3u);  // lamps may overlap a light or leave the frame
  // The search for the station below its reflection stays bounded: smaller
  // sets on blobs either image uses are not searched again (72 hypotheses
  // here; 464 when they were, and 10x the time: docs/benchmarks.md).
  EXPECT_LT(r.match.hypotheses, 200) << r.match.hypotheses;
}

TEST(Match, OffRingLightsAreMatchedByReprojection) {
  // ring8_plus_offplane: one light off the ring breaks the symmetry;
  // two_depths (two squares of identical lights) keeps a 4-fold one.
  for (const char* name : {"ring8_plus_offplane", "two_depths"}) {
    const Layout layout = FixtureLayout(name);
    const Rigid3d truth = FrontPose(5000, 20.0);
    const render::RenderedFrame f =
        render::RenderStation(FixtureCamera(), layout, truth, render::RenderOptions{});
    const FrameResult r = RunPipeline(layout, f);
    ASSERT_TRUE(r.has_pose()) << name << ": " << r.status << " " << r.message;
    EXPECT_EQ(r.match.best.matched, static_cast<int>(layout.landmarks.size())) << name;
    if (std::string(name) == "two_depths") {
      EXPECT_EQ(r.status, FrameStatus::kAmbiguous);
      EXPECT_EQ(r.match.alternatives.size(), 3u);
      EXPECT_LT((r.match.best.cam_from_station.translation - truth.translation).norm(),
                5.0);
    } else {
      EXPECT_EQ(r.status, FrameStatus::kOk);
      EXPECT_TRUE(groundtest::ScoreFrame(f, truth, r).correct) << name;
    }
  }
}

TEST(Match, TooFewLightsIsAPartialObservation) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  const render::RenderedFrame f = render::RenderStation(
      FixtureCamera(), layout, FrontPose(4000), render::RenderOptions{});
  FramePipelineOptions o;
  o.detector.roi = cv::Rect(0, 0, 560, 960);  // the left-most lights only
  const FrameResult r = RunPipeline(layout, f, o);
  EXPECT_EQ(r.status, FrameStatus::kPartialObservation);
  EXPECT_FALSE(r.has_pose());
  EXPECT_GE(r.detection.blobs.size(), 1u);
  EXPECT_LT(r.detection.blobs.size(), 4u);
  EXPECT_EQ(r.match.unmatched.size(), r.detection.blobs.size());  // each one reported
}

// A blob list from a caller (not the detector) with centroids outside the
// image: those are named and left out, the others matched (found by
// fuzz_matcher, where such blobs made the search slow).
// A station built 2 cm off its drawing (each light moved by up to 35 mm):
// with the gate on centroid noise alone the full, right assignment fails
// it (a subset of the lights may still pass), and when nothing passes the
// message says the residuals point at the layout; stating the layout's
// error (layout_sigma_mm) admits the full assignment. The search is capped
// (2000 hypotheses) to keep the test quick under the sanitizers.
TEST(Match, AStatedLayoutErrorAdmitsTheRightAssignment) {
  const Layout drawing = FixtureLayout("ring8_distinguished");
  Layout built = drawing;
  std::mt19937_64 rng = test_random::TestRng();
  std::normal_distribution<double> mm(0.0, 20.0);
  for (auto& lm : built.landmarks)
    lm.position_in_station_mm += Eigen::Vector3d{mm(rng), mm(rng), 0.0};
  const Rigid3d truth = FrontPose(3000, 30.0);
  const render::RenderedFrame f =
      render::RenderStation(FixtureCamera(), built, truth, render::RenderOptions{});
  FramePipelineOptions o;
  o.match.max_hypotheses = 2000;
  const FrameResult strict = RunPipeline(drawing, f, o);
  EXPECT_FALSE(strict.has_pose() && strict.match.best.matched == 8)
      << strict.status << ": " << strict.message;
  if (strict.status == FrameStatus::kNoConsistentAssignment) {
    EXPECT_NE(strict.message.find("point at the layout or the intrinsics"),
              std::string::npos)
        << strict.message;
  }
  o.match.layout_sigma_mm = 20.0;
  const FrameResult stated = RunPipeline(drawing, f, o);
  ASSERT_TRUE(stated.has_pose()) << stated.status << ": " << stated.message;
  EXPECT_EQ(stated.match.best.matched, 8);
  const groundtest::FrameScore score = groundtest::ScoreFrame(f, truth, stated);
  // The right lights; the pose carries the layout's error, in position and
  // in rotation (7.3 deg measured: 2 cm per light tilts a 3 m view of a
  // planar ring), more than the robustness score's 2 deg allows.
  EXPECT_TRUE(score.assignment_correct);
  EXPECT_LT(score.position_error_mm, 0.03 * 3000.0);
  EXPECT_LT(score.rotation_error_deg, 10.0);
}

// A light cut by the image's edge shows part of its disc: its centroid lies
// inwards of the light's (3.8 px here), so its centre is the circle through
// the outline's uncut part (lights/src/cut_disc.h: 0.05 px off), and its
// sigma is that fit's. The pose is as good as with the light whole: 0.50
// deg of rotation error when the centroid weighed as much as the seven whole
// lights, under 0.05 deg with it weighed at a quarter of its radius, and so
// with the circle's centre at its own sigma.
TEST(Match, ALightCutByTheEdgeIsCentredOnItsDisc) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  const Rigid3d truth = MakeCamFromStation({5.0, -3.0, 10.0}, {1380.0, -100.0, 3000.0});
  const render::RenderedFrame f =
      render::RenderStation(FixtureCamera(), layout, truth, render::RenderOptions{});
  const FrameResult r = RunPipeline(layout, f);
  ASSERT_EQ(r.status, FrameStatus::kOk) << r.message;
  ASSERT_EQ(r.match.best.matched, 8);
  const int cut = r.match.best.blob_of_light[0];
  ASSERT_GE(cut, 0);
  const Blob& b = r.detection.blobs[cut];
  ASSERT_TRUE(b.border_cut);
  EXPECT_LT((b.centroid_px - f.lights[0].pixel).norm(), 0.3);
  EXPECT_LE((b.centroid_px - f.lights[0].pixel).cwiseAbs().maxCoeff(),
            2.5 * b.centroid_sigma_px);
  const groundtest::FrameScore s = groundtest::ScoreFrame(f, truth, r);
  EXPECT_TRUE(s.correct);
  EXPECT_LT(s.rotation_error_deg, 0.05);
  EXPECT_LT(s.position_error_mm, 0.5);
}

TEST(Match, BlobsOutsideTheImageAreNamed) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  const render::RenderedFrame f = render::RenderStation(
      FixtureCamera(), layout, FrontPose(5000), render::RenderOptions{});
  FramePipelineOptions o;
  const FrameResult clean = RunPipeline(layout, f, o);
  ASSERT_TRUE(clean.has_pose()) << clean.message;
  std::vector<Blob> blobs = clean.detection.blobs;
  Blob outside = blobs.front();
  outside.centroid_px = Eigen::Vector2d(700.0, 3200.0);
  blobs.push_back(outside);
  std::string error;
  const auto matcher = LightMatcher::Create(FixtureCamera(), layout, {}, &error);
  ASSERT_TRUE(matcher) << error;
  const MatchResult r = matcher->Match(blobs, true);
  ASSERT_TRUE(r.has_pose()) << r.message;
  bool named = false;
  for (const auto& u : r.unmatched)
    named = named || (u.blob == static_cast<int>(blobs.size()) - 1 &&
                      u.reason == "outside the image");
  EXPECT_TRUE(named);
}

TEST(Match, BlackFrameAndWrongSizeHaveAStatus) {
  const Layout layout = MakePaperStationLayout();
  render::RenderedFrame f;
  f.image = cv::Mat(960, 1280, CV_8UC3, cv::Scalar::all(0));
  EXPECT_EQ(RunPipeline(layout, f).status, FrameStatus::kNoLights);
  f.image = cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0));
  const FrameResult r = RunPipeline(layout, f);
  EXPECT_EQ(r.status, FrameStatus::kInvalidImage);
  EXPECT_NE(r.message.find("640 x 480 px"), std::string::npos) << r.message;
}

TEST(Survey, CameraFixIsWhereTheStationFrameSaysItIs) {
  navigation::StationSurvey s;
  s.latitude_deg = 36.0;
  s.longitude_deg = 120.0;
  s.depth_m = 20.0;
  s.attitude.heading_deg = 90.0;  // station z (into the dock) points east
  // 10 m in front of the dock (station -z) and 2 m above it (station -y).
  const navigation::NavigationFix fix =
      navigation::CameraNavigationFix(s, Eigen::Vector3d(0.0, -2000.0, -10000.0));
  EXPECT_NEAR(fix.ned_from_station_m.x(), 0.0, 1e-9);
  EXPECT_NEAR(fix.ned_from_station_m.y(), -10.0, 1e-9);
  EXPECT_NEAR(fix.ned_from_station_m.z(), -2.0, 1e-9);
  EXPECT_NEAR(fix.depth_m, 18.0, 1e-3);
  EXPECT_NEAR(fix.latitude_deg, 36.0, 1e-6);
  EXPECT_LT(fix.longitude_deg, 120.0);
  EXPECT_NEAR((120.0 - fix.longitude_deg) * 111320.0 * std::cos(36.0 * M_PI / 180.0),
              10.0, 0.05);
  std::string error;
  EXPECT_FALSE(navigation::ParseStationSurveyYaml(
      "latitude_deg: 95\nlongitude_deg: 0\ndepth_m: 1\nheading_deg: 0\n", "s.yaml",
      &error));
  EXPECT_NE(error.find("s.yaml: latitude_deg"), std::string::npos) << error;
  EXPECT_FALSE(navigation::ParseStationSurveyYaml(
      "latitude_deg: 1\nlongitude_deg: 0\nheading_deg: 0\n", "s.yaml", &error));
  EXPECT_NE(error.find("depth_m: missing"), std::string::npos) << error;
}

}  // namespace
}  // namespace dockbench::lights

namespace dockbench::lights {
namespace {

// --colour-key auto on a render whose far LEDs the key sees but refuses
// (4 components, all too small and pale for its tests): the frame is
// detected again by the threshold, as when the key finds nothing. It was 0
// usable blobs and no pose for 19 frames of the clear-water approach
// (docs/tracking-renders.md).
TEST(ColourKeyAuto, FallsBackToTheThresholdWhenTheKeyRefusesEveryComponent) {
  const CameraModel camera = FixtureCamera("donn_pool_720x576");
  const Layout layout = FixtureLayout("donn_pool_station_drawing");
  render::DockingTrajectory d;
  d.from_m = 12.0;
  d.to_m = 0.5;
  d.speed_m_s = 1.0;
  d.fps = 15.0;
  const render::TimedPose frame30 = render::DockingApproach(d)[30];
  render::RenderOptions ro;
  ro.water = *render::WaterTypeByName("clear");
  ro.seed = DeriveSeed(4, 30);
  const cv::Mat image =
      render::RenderStation(camera, layout, frame30.cam_from_station, ro).image;
  DetectorOptions keyed;
  std::string error;
  ASSERT_TRUE(
      ChooseColourKey(ColourKeyChoice::kLayout, layout, &keyed.colour_key, &error));
  const LightDetection by_key = DetectLights(image, keyed);
  ASSERT_TRUE(by_key.colour_keyed);
  EXPECT_GT(by_key.components, 0);
  EXPECT_TRUE(by_key.blobs.empty());
  DetectorOptions automatic;
  ASSERT_TRUE(
      ChooseColourKey(ColourKeyChoice::kAuto, layout, &automatic.colour_key, &error));
  const LightDetection fallen_back = DetectLights(image, automatic);
  EXPECT_FALSE(fallen_back.colour_keyed);
  EXPECT_EQ(fallen_back.blobs.size(), 8u);
}

}  // namespace

// A bright light's flanks carry the sensor's shot noise, above the noise the
// background shows (the renderer: 0.01 of full scale at full scale beside a
// read noise of 0.004). Told it (shot_noise), the stated sigma of near
// lights in clear water, 2-3.5 m, is their error's; without it they are
// stated too quiet.
TEST(Detect, ABrightLightsShotNoiseIsInItsSigmaWhenTheCameraStatesIt) {
  const CameraModel camera = test_fixtures::FixtureCamera("donn_pool_720x576");
  const Layout layout = FixtureLayout("donn_pool_station_drawing");
  auto rms_z = [&](double shot_noise) {
    DetectorOptions keyed;
    keyed.colour_key.colour = "blue";
    keyed.centroid_sigma_floor_px = 0.0;  // the noise model alone
    keyed.shot_noise = shot_noise;
    double sum_z2 = 0.0;
    int n = 0;
    for (int i = 0; i < 30; ++i) {
      render::RenderOptions o;
      o.seed = 900 + i;
      const render::RenderedFrame f =
          render::RenderStation(camera, layout, FrontPose(2000.0 + 50.0 * i, 7.0 * i), o);
      const LightDetection d = DetectLights(f.image, keyed);
      for (const render::RenderedLight& l : f.lights) {
        if (!l.visible()) continue;
        const Blob* nearest = test_fixtures::NearestBlob(d.blobs, l.pixel);
        // Whole lights: a border-cut one's sigma is a quarter of its radius.
        if (!nearest || nearest->border_cut ||
            (nearest->centroid_px - l.pixel).norm() > 1.0)
          continue;
        sum_z2 +=
            ((nearest->centroid_px - l.pixel) / nearest->centroid_sigma_px).squaredNorm();
        n += 2;
      }
    }
    EXPECT_GT(n, 300);
    return std::sqrt(sum_z2 / n);
  };
  const double told = rms_z(render::RenderOptions{}.shot_noise), untold = rms_z(0.0);
  std::printf(
      "near lights: error / stated sigma RMS %.2f told the shot noise, %.2f not\n", told,
      untold);
  // Measured 1.31 and 1.81 (1.15 and 1.59 on the renders before their discs
  // were blurred before sampling): the keyed centre is the core's
  // (core_centre.h), its sigma the keyed centroid's noise and pixel grid,
  // which does not model the core's own error (docs/lights.md, "The
  // renderer's blur").
  EXPECT_GT(told, 0.8);
  EXPECT_LT(told, 1.45);
  EXPECT_GT(untold, 1.15 * told);
}

}  // namespace dockbench::lights
