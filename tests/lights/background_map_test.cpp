// The water's level over the frame (lights/src/background_map.h) and the
// windowed centroid that subtracts its slope (windowed_centroid.h), lies
// inside its crop, states each pixel's noise as a sensor makes it and a
// clipped core's pixel grid.
#include "background_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <utility>
#include <vector>

#include "blob_photometry.h"
#include "dockbench/lights/threshold.h"
#include "windowed_centroid.h"

namespace dockbench::lights::internal {
namespace {

constexpr int kCols = 720, kRows = 576;

// Water lit from above and towards the middle (the renderer's, render.cpp,
// without the kink its cone has at the middle, which 48 px tiles round by up
// to 2.5 counts here): 60 counts from top to bottom, 40 from the middle to a
// corner, five times as steep as the renderer's default, so that a tile's
// quantisation does not hide it.
double WaterLevel(double u, double v) {
  const double x = (u - 0.5 * kCols) / kCols, y = (v - 0.5 * kRows) / kRows;
  return 100.0 + 60.0 * (0.5 - v / kRows) - 80.0 * (x * x + y * y);
}

// A Gaussian spot of peak counts and sigma px at centre.
double Spot(double u, double v, const cv::Point2d& centre, double peak, double sigma) {
  const double d2 = (u - centre.x) * (u - centre.x) + (v - centre.y) * (v - centre.y);
  return peak * std::exp(-0.5 * d2 / (sigma * sigma));
}

BackgroundMap Map(const cv::Mat& channel, const cv::Mat& foreground, double pixel_noise) {
  cv::Mat integral;
  cv::integral(channel, integral, CV_64F);
  return BackgroundMap(channel, integral, foreground, pixel_noise);
}

TEST(BackgroundMap, FollowsTheWatersSlopeAndNotItsLights) {
  // A light with a wide halo in the middle of a tile, which it lifts by
  // more than a pixel's noise.
  const cv::Point2d kWideHalo(552, 120);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.1);
  // Bright lights the threshold masks, and their halos (a fifth of the peak,
  // three times as wide) below it, which no mask covers.
  const cv::Point2d lights[] = {{100, 100}, {380, 290}, {600, 450}, {250, 500}};
  cv::Mat channel(kRows, kCols, CV_8U), foreground(kRows, kCols, CV_8U, cv::Scalar(0));
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kCols; ++c) {
      double value = WaterLevel(c, r) + noise(rng);
      for (const cv::Point2d& p : lights)
        value += Spot(c, r, p, 150.0, 2.0) + Spot(c, r, p, 30.0, 6.0);
      value += Spot(c, r, kWideHalo, 150.0, 2.0) + Spot(c, r, kWideHalo, 40.0, 10.0);
      channel.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(value);
      if (value - WaterLevel(c, r) > 20.0) foreground.at<std::uint8_t>(r, c) = 255;
    }
  const BackgroundMap map = Map(channel, foreground, 1.1);
  ASSERT_FALSE(map.empty());
  // What a window sees of the slope: the rise over 10 px either side of a
  // point, against the water's, everywhere but within a halo's reach of a
  // light (3 sigma and a tile: a halo lifts tiles by less than a pixel's
  // noise, which the median keeps).
  double worst_level = 0.0, worst_rise = 0.0, error2 = 0.0, truth2 = 0.0;
  int n = 0;
  for (int v = 10; v < kRows - 10; v += 7)
    for (int u = 10; u < kCols - 10; u += 7) {
      bool near = false;
      for (const cv::Point2d& p : lights) near |= std::hypot(u - p.x, v - p.y) < 66.0;
      near |= std::hypot(u - kWideHalo.x, v - kWideHalo.y) < 30.0;
      if (near) continue;
      worst_level = std::max(worst_level, std::abs(map.At(u, v) - WaterLevel(u, v)));
      for (const auto& [du, dv] : {std::pair{10, 0}, std::pair{0, 10}}) {
        const double rise = map.At(u + du, v + dv) - map.At(u - du, v - dv);
        const double truth = WaterLevel(u + du, v + dv) - WaterLevel(u - du, v - dv);
        worst_rise = std::max(worst_rise, std::abs(rise - truth));
        error2 += (rise - truth) * (rise - truth);
        truth2 += truth * truth;
        ++n;
      }
    }
  const double rms_error = std::sqrt(error2 / n), rms_truth = std::sqrt(truth2 / n);
  std::printf(
      "background map: worst level error %.2f counts; rise over 20 px: rms %.3f "
      "(water's %.3f), worst %.3f\n",
      worst_level, rms_error, rms_truth, worst_rise);
  // Measured 0.36 counts; rise rms 0.05 of the water's 2.0, worst 0.42 at
  // the top edge, where the outer tiles' slope is the water's 24 px further
  // in (its curvature, 5e-4 counts per px^2 here). The 3 x 3 median on every
  // tile: 0.90 counts, rise worst 0.61.
  EXPECT_LT(worst_level, 0.5);
  // The wide halo's tile, taken from its neighbours, against its own level
  // (no tile is an outlier by a billion counts).
  const BackgroundMap unfiltered = Map(channel, foreground, 1e9);
  const double lift =
      map.At(kWideHalo.x, kWideHalo.y) - WaterLevel(kWideHalo.x, kWideHalo.y);
  const double own =
      unfiltered.At(kWideHalo.x, kWideHalo.y) - WaterLevel(kWideHalo.x, kWideHalo.y);
  std::printf("under the wide halo: %.2f counts over the water, its tile's own %.2f\n",
              lift, own);
  EXPECT_LT(std::abs(lift), 1.0);
  EXPECT_LT(std::abs(lift), 0.25 * own);
  EXPECT_LT(rms_error, 0.1 * rms_truth);
  EXPECT_LT(worst_rise, 0.5);
}

// A faint light on the slope, its windowed centre over many noise draws:
// with the ring's level alone the window leans up the slope, with the map it
// does not.
TEST(WindowedCentroid, AFaintLightOnTheWatersSlopeIsNotDrawnUpIt) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1.1);
  // At the upper left, where the water rises towards the middle and the top
  // (0.06 and 0.05 counts a pixel); the peak 25 counts, sigma 1.2 px.
  const cv::Point2d truth(160.3, 170.6);
  const cv::Rect crop(140, 150, 40, 40);
  PhotometryContext x;
  x.pixel_noise = 1.1;
  x.sigma_n = 1.1;
  // The frame once (its map is the frame's), then the crop's pixels drawn
  // again for each of the draws.
  cv::Mat channel(kRows, kCols, CV_8U), foreground(kRows, kCols, CV_8U, cv::Scalar(0));
  auto draw = [&](const cv::Rect& area) {
    for (int r = area.y; r < area.y + area.height; ++r)
      for (int c = area.x; c < area.x + area.width; ++c) {
        const double light = Spot(c, r, truth, 25.0, 1.2);
        channel.at<std::uint8_t>(r, c) =
            cv::saturate_cast<std::uint8_t>(WaterLevel(c, r) + light + noise(rng));
        if (light > 5.0) foreground.at<std::uint8_t>(r, c) = 255;
      }
  };
  draw(cv::Rect(0, 0, kCols, kRows));
  const BackgroundMap map = Map(channel, foreground, 1.1);
  cv::Mat labels(crop.size(), CV_32S, cv::Scalar(0));
  for (int r = 0; r < crop.height; ++r)
    for (int c = 0; c < crop.width; ++c)
      if (foreground.at<std::uint8_t>(r + crop.y, c + crop.x)) labels.at<int>(r, c) = 1;
  BandCrop band;
  band.rect = crop;
  band.channel = channel(crop);
  band.labels = &labels;
  double with_u = 0.0, with_v = 0.0, level_u = 0.0, level_v = 0.0;
  const int draws = 1000;
  for (int i = 0; i < draws; ++i) {
    draw(crop);
    // The ring's level at the light, as the photometry's median gives it.
    const double background = WaterLevel(truth.x, truth.y);
    const Eigen::Vector2d start(truth.x - crop.x + 0.2, truth.y - crop.y - 0.2);
    x.background_map = &map;
    const WindowedCentroidResult with =
        WindowedCentroid(band, 1, background, 1.8, start, x);
    x.background_map = nullptr;
    const WindowedCentroidResult level =
        WindowedCentroid(band, 1, background, 1.8, start, x);
    ASSERT_TRUE(with.ok && level.ok);
    with_u += with.centre_px.x() + crop.x - truth.x;
    with_v += with.centre_px.y() + crop.y - truth.y;
    level_u += level.centre_px.x() + crop.x - truth.x;
    level_v += level.centre_px.y() + crop.y - truth.y;
  }
  with_u /= draws, with_v /= draws, level_u /= draws, level_v /= draws;
  std::printf(
      "windowed centre's bias on the slope: level window %+.4f, %+.4f px; with the "
      "map %+.4f, %+.4f px\n",
      level_u, level_v, with_u, with_v);
  // Up the slope is +u and -v here. Measured: level window +0.037, -0.028
  // px; with the map -0.004, +0.007 (the map's own slope error there, a
  // tenth of a count over the window's width).
  EXPECT_GT(level_u, 0.01);
  EXPECT_LT(level_v, -0.01);
  EXPECT_LT(std::hypot(with_u, with_v), 0.25 * std::hypot(level_u, level_v));
}

// A near light whose window the crop would cut (the band's rows and their
// six-pixel margin), measured with the ring's level, which its halo lifts
// above the water: the window shrinks to lie inside the crop, so what the
// level leaves over pulls it from neither side.
TEST(WindowedCentroid, AWindowTheCropWouldCutShrinksToLieInside) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.1);
  const cv::Point2d truth(40.4, 30.3);
  // Ten rows below the light, thirty above and to each side.
  const cv::Rect crop(0, 0, 81, 41);
  cv::Mat channel(crop.size(), CV_8U), labels(crop.size(), CV_32S, cv::Scalar(0));
  auto light = [&](int r, int c) {
    return Spot(c, r, truth, 120.0, 3.5) + Spot(c, r, truth, 30.0, 8.0);
  };
  for (int r = 0; r < crop.height; ++r)
    for (int c = 0; c < crop.width; ++c)
      if (light(r, c) > 20.0) labels.at<int>(r, c) = 1;
  PhotometryContext x;
  x.pixel_noise = 1.1;
  x.sigma_n = 1.1;
  BandCrop band;
  band.rect = crop;
  band.channel = channel;
  band.labels = &labels;
  constexpr double kWater = 40.0;
  // The ring's median, a few pixels outside the blob: on the halo.
  const double ring_level = kWater + light(static_cast<int>(truth.y), 52);
  double bias_u = 0.0, bias_v = 0.0;
  const int draws = 300;
  for (int i = 0; i < draws; ++i) {
    for (int r = 0; r < crop.height; ++r)
      for (int c = 0; c < crop.width; ++c)
        channel.at<std::uint8_t>(r, c) =
            cv::saturate_cast<std::uint8_t>(kWater + light(r, c) + noise(rng));
    const WindowedCentroidResult w = WindowedCentroid(
        band, 1, ring_level, 6.0, Eigen::Vector2d(truth.x + 0.1, truth.y - 0.1), x);
    ASSERT_TRUE(w.ok);
    bias_u += w.centre_px.x() - truth.x;
    bias_v += w.centre_px.y() - truth.y;
  }
  bias_u /= draws, bias_v /= draws;
  std::printf("windowed centre by the crop's edge: bias %+.4f, %+.4f px\n", bias_u,
              bias_v);
  // Measured +0.0000, -0.0002 px; a window the crop cuts (3 sigma and a
  // pixel reach 19 px, the crop's edge 10.7) -0.0006, +0.0741.
  EXPECT_LT(std::abs(bias_u), 0.005);
  EXPECT_LT(std::abs(bias_v), 0.005);
}

// A colour frame's channel is two addWeighted passes, each rounded to 8
// bits; a faint blue light on dim water, over many noise draws: the window
// over the planes' own weighted sum scatters less than over the rounded
// channel, and its stated sigma is that scatter.
TEST(WindowedCentroid, AColourLightIsWeighedInItsPlanesNotTheRoundedChannel) {
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 1.05);
  const cv::Point2d truth(30.3, 20.6);
  const cv::Rect crop(0, 0, 61, 41);
  // The renders' blue LED at 10 m in coastal water: B and G about 30 counts
  // over water of 9 (B, G) and 4 (R).
  const Eigen::Vector3d water(9.0, 9.0, 4.0), light(30.0, 32.0, 1.0);
  const Eigen::Vector3d weights(0.5, 0.4, 0.1);
  std::vector<cv::Mat> planes(3);
  for (auto& p : planes) p.create(crop.size(), CV_8U);
  cv::Mat channel, labels(crop.size(), CV_32S, cv::Scalar(0));
  for (int r = 0; r < crop.height; ++r)
    for (int c = 0; c < crop.width; ++c)
      if (Spot(c, r, truth, 1.0, 1.2) > 0.2) labels.at<int>(r, c) = 1;
  PhotometryContext x;
  x.colour = true;
  x.plane_weights_bgr = weights;
  BandCrop band;
  band.rect = crop;
  band.labels = &labels;
  band.planes = planes;
  std::vector<Eigen::Vector2d> exact, rounded;
  double stated2 = 0.0;
  const int draws = 1500;
  for (int i = 0; i < draws; ++i) {
    for (int ch = 0; ch < 3; ++ch)
      for (int r = 0; r < crop.height; ++r)
        for (int c = 0; c < crop.width; ++c)
          planes[ch].at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(
              water[ch] + light[ch] * Spot(c, r, truth, 1.0, 1.2) + noise(rng));
    // As SelectChannel makes it.
    cv::addWeighted(planes[0], weights[0], planes[1], weights[1], 0.0, channel);
    cv::addWeighted(channel, 1.0, planes[2], weights[2], 0.0, channel);
    band.channel = channel;
    x.pixel_noise = EstimatePixelNoise(channel);
    const double level = weights.dot(water);
    const Eigen::Vector2d start(truth.x + 0.1, truth.y - 0.1);
    // As the detector reads it: each plane's pixel noise.
    for (int ch = 0; ch < 3; ++ch) x.plane_noise_bgr[ch] = EstimatePixelNoise(planes[ch]);
    const WindowedCentroidResult e = WindowedCentroid(band, 1, level, 1.5, start, x);
    x.plane_noise_bgr.setZero();  // the channel's
    const WindowedCentroidResult c = WindowedCentroid(band, 1, level, 1.5, start, x);
    ASSERT_TRUE(e.ok && c.ok);
    exact.push_back(e.centre_px);
    rounded.push_back(c.centre_px);
    stated2 += e.sigma_px * e.sigma_px;
  }
  auto scatter = [](const std::vector<Eigen::Vector2d>& v) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : v) mean += p / v.size();
    double s2 = 0.0;
    for (const auto& p : v) s2 += (p - mean).squaredNorm() / (2.0 * (v.size() - 1));
    return std::sqrt(s2);
  };
  const double exact_scatter = scatter(exact), rounded_scatter = scatter(rounded);
  const double stated = std::sqrt(stated2 / draws);
  std::printf(
      "colour light's windowed centre scatter: planes' sum %.4f px (stated %.4f), "
      "rounded channel %.4f px\n",
      exact_scatter, stated, rounded_scatter);
  // Measured: the planes' sum 0.0213 px, stated 0.0213; the rounded
  // channel 0.0261.
  EXPECT_LT(exact_scatter, 0.95 * rounded_scatter);
  EXPECT_GT(stated / exact_scatter, 0.9);
  EXPECT_LT(stated / exact_scatter, 1.1);
}

// A gray light on water three times as bright as the frame's mean, where
// its pixel noise was measured (as MeasurePixelNoise reads a frame whose
// water is mostly dimmer): read noise 1 count, shot noise 0.01 of full
// scale (0.0255 count^2 per count). The stated sigma is the centre's
// scatter over many draws only when the water's own shot noise at the
// light is counted; taking the pixel noise for the water's there (its
// level the light's water) states it too small.
TEST(WindowedCentroid, ALightOnBrighterWaterHasThatWatersShotNoise) {
  std::mt19937 rng(21);
  std::normal_distribution<double> unit(0.0, 1.0);
  const cv::Point2d truth(30.4, 20.7);
  const cv::Rect crop(0, 0, 61, 41);
  const double water = 60.0, frame_level = 20.0, peak = 50.0, read2 = 1.0, shot = 0.0255;
  cv::Mat channel(crop.size(), CV_8U), labels(crop.size(), CV_32S, cv::Scalar(0));
  for (int r = 0; r < crop.height; ++r)
    for (int c = 0; c < crop.width; ++c)
      if (Spot(c, r, truth, 1.0, 1.2) > 0.2) labels.at<int>(r, c) = 1;
  PhotometryContext x;
  x.shot_noise = 0.01;
  x.pixel_noise = std::sqrt(read2 + shot * frame_level + 1.0 / 12.0);
  BandCrop band;
  band.rect = crop;
  band.labels = &labels;
  std::vector<Eigen::Vector2d> centres;
  double stated2 = 0.0, level_stated2 = 0.0;
  const int draws = 1500;
  for (int i = 0; i < draws; ++i) {
    for (int r = 0; r < crop.height; ++r)
      for (int c = 0; c < crop.width; ++c) {
        const double value = water + peak * Spot(c, r, truth, 1.0, 1.2);
        channel.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(
            value + std::sqrt(read2 + shot * value) * unit(rng));
      }
    band.channel = channel;
    const Eigen::Vector2d start(truth.x - 0.1, truth.y + 0.1);
    x.pixel_noise_level = frame_level;
    const WindowedCentroidResult w = WindowedCentroid(band, 1, water, 1.8, start, x);
    x.pixel_noise_level = water;  // the pixel noise taken for the water's here
    const WindowedCentroidResult as_water =
        WindowedCentroid(band, 1, water, 1.8, start, x);
    ASSERT_TRUE(w.ok && as_water.ok);
    centres.push_back(w.centre_px);
    stated2 += w.sigma_px * w.sigma_px;
    level_stated2 += as_water.sigma_px * as_water.sigma_px;
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : centres) mean += p / draws;
  double s2 = 0.0;
  for (const auto& p : centres) s2 += (p - mean).squaredNorm() / (2.0 * (draws - 1));
  const double scatter = std::sqrt(s2), stated = std::sqrt(stated2 / draws),
               as_water_stated = std::sqrt(level_stated2 / draws);
  std::printf(
      "light on bright water: scatter %.4f px, stated %.4f, with the pixel noise taken "
      "for the water's %.4f\n",
      scatter, stated, as_water_stated);
  // Measured: scatter 0.0313 px, stated 0.0319; taken for the water's
  // 0.0257 (the windowed centroid's model before 2026-12-25).
  EXPECT_NEAR(stated / scatter, 1.0, 0.07);
  EXPECT_LT(as_water_stated / scatter, 0.9);
}

// A light whose core clips has a knee where it clips, which the window's sum
// over the pixels aliases (windowed_centroid.cpp, ClipGridVariance): a
// Gaussian spot clipped at a third of its peak is centred off by where it
// falls on the pixel grid, beyond its noise, and the sigma states it; an
// unclipped spot is not, and states none of it.
TEST(WindowedCentroid, AClippedLightStatesItsPixelGridsError) {
  const cv::Rect crop(0, 0, 41, 41);
  const double water = 20.0;
  cv::Mat channel(crop.size(), CV_8U), labels(crop.size(), CV_32S, cv::Scalar(0));
  PhotometryContext x;
  x.pixel_noise = 0.05;  // a sigma to state; the error is the grid's
  x.pixel_noise_level = water;
  BandCrop band;
  band.rect = crop;
  band.labels = &labels;
  auto errors = [&](double peak) {
    double error2 = 0.0, stated2 = 0.0;
    const int places = 8;
    for (int i = 0; i < places; ++i)
      for (int j = 0; j < places; ++j) {
        const cv::Point2d truth(20.0 + (i + 0.5) / places, 20.0 + (j + 0.5) / places);
        for (int r = 0; r < crop.height; ++r)
          for (int c = 0; c < crop.width; ++c) {
            const double value = water + Spot(c, r, truth, peak, 1.2);
            channel.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(value);
            labels.at<int>(r, c) = value > water + 10.0 ? 1 : 0;
          }
        band.channel = channel;
        const WindowedCentroidResult w = WindowedCentroid(
            band, 1, water, 1.8, Eigen::Vector2d(truth.x + 0.1, truth.y - 0.1), x);
        EXPECT_TRUE(w.ok);
        error2 += (w.centre_px - Eigen::Vector2d(truth.x, truth.y)).squaredNorm() / 2.0;
        stated2 += w.sigma_px * w.sigma_px;
      }
    return std::pair{std::sqrt(error2 / (places * places)),
                     std::sqrt(stated2 / (places * places))};
  };
  const auto [clipped_error, clipped_stated] = errors(3.0 * (255.0 - water));
  const auto [error, stated] = errors(0.8 * (255.0 - water));
  std::printf(
      "clipped spot: error RMS per axis %.4f px, stated %.4f; unclipped %.4f, stated "
      "%.4f\n",
      clipped_error, clipped_stated, error, stated);
  EXPECT_GT(clipped_error, 3.0 * error);
  EXPECT_GT(clipped_stated / clipped_error, 0.7);
  EXPECT_LT(clipped_stated / clipped_error, 1.4);
  EXPECT_LT(stated, 0.3 * clipped_stated);
}

}  // namespace
}  // namespace dockbench::lights::internal
