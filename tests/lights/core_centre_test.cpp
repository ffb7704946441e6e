// The centre of a keyed light is its core's (lights/src/core_centre.h), also
// where a bright structure touches the light; its sigma says how good it is.
// Drawn lights with truth: the pool footage's kind of LED (white core, blue
// halo) beside a lit bracket or the funnel's rim, at random sub-pixel
// positions, gaps and widths.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "dockbench/lights/detect.h"
#include "drawn_lights.h"

namespace dockbench::lights {
namespace {

using test_fixtures::DrawBlueLed;

struct Trial {
  double error_px = 0.0, sigma_px = 0.0;
  bool found = false;
};

// One light of halo width 6-10 px and a neutral white bar (a bracket lit by
// the light, or the rim) whose near edge lies 0.2-1.0 halo widths from the
// light's centre (the white core reaches about 0.6), 3-10 px wide, at any
// angle, with the frame's noise.
Trial TouchedLight(std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  cv::Mat image(160, 160, CV_8UC3, cv::Scalar(80, 100, 105));
  const Eigen::Vector2d centre(80.0 + unit(*rng), 80.0 + unit(*rng));
  const double halo = 6.0 + 4.0 * unit(*rng);
  DrawBlueLed(&image, centre, halo);
  const double angle = 2.0 * M_PI * unit(*rng);
  const Eigen::Vector2d normal(std::cos(angle), std::sin(angle));
  const double gap = (0.2 + 0.8 * unit(*rng)) * halo, width = 3.0 + 7.0 * unit(*rng);
  const double level = 225.0 + 30.0 * unit(*rng);
  std::normal_distribution<double> noise(0.0, 2.0);
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const double along = (Eigen::Vector2d(c, r) - centre).dot(normal);
      auto& p = image.at<cv::Vec3b>(r, c);
      // A bar in front of the halo, blurred over a pixel at its edges.
      const double cover =
          std::clamp(std::min(along - gap, gap + width - along) + 0.5, 0.0, 1.0);
      for (int ch = 0; ch < 3; ++ch)
        p[ch] = cv::saturate_cast<std::uint8_t>((1.0 - cover) * p[ch] + cover * level +
                                                noise(*rng));
    }
  DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  const LightDetection d = DetectLights(image, keyed);
  Trial t;
  for (const Blob& b : d.blobs) {
    const double e = (b.centroid_px - centre).norm();
    if (!t.found || e < t.error_px) {
      t.found = e < halo;
      t.error_px = e;
      t.sigma_px = b.centroid_sigma_px;
    }
  }
  return t;
}

TEST(CoreCentre, ALightTouchedByABrightStructureIsCentredOnItsCore) {
  std::mt19937 rng(20261223);
  double sum_e2 = 0.0, sum_s2 = 0.0, worst = 0.0;
  int found = 0, within_1px = 0;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const Trial t = TouchedLight(&rng);
    if (!t.found) continue;
    ++found;
    sum_e2 += t.error_px * t.error_px;
    sum_s2 += t.sigma_px * t.sigma_px;
    worst = std::max(worst, t.error_px);
    within_1px += t.error_px <= 1.0;
  }
  const double rms_e = std::sqrt(sum_e2 / found), rms_s = std::sqrt(sum_s2 / found);
  // The sigma is per axis (the pose weighs u and v by it): the distance's
  // RMS over the two axes is what it states.
  const double rms_axis = rms_e / std::sqrt(2.0);
  std::printf(
      "touched lights: %d of %d found; rms error %.3f px (%.3f per axis), worst %.2f, "
      "within 1 px %.1f %%; rms stated sigma %.3f px (ratio per axis %.2f)\n",
      found, n, rms_e, rms_axis, worst, 100.0 * within_1px / found, rms_s,
      rms_axis / rms_s);
  EXPECT_GE(found, 0.95 * n);
  // The blob's centroid before the core centre: rms 2.0 px, worst 4.4, its
  // sigma 0.07 px (ratio 28), over 300 such lights.
  EXPECT_LT(rms_e, 0.8);
  EXPECT_LT(worst, 2.5);
  // The stated sigma covers the error. It is twice the error here (ratio
  // 0.48 per axis; 0.98 with the pull's term alone, which kPullSigma is
  // set by): the bar cuts into the white core, which the sigma counts as a
  // merged core (rendered_core_test.cpp, where it is the error), but the
  // core's centre survives the cut (docs/lights.md).
  EXPECT_GT(rms_axis / rms_s, 0.35);
  EXPECT_LT(rms_axis / rms_s, 1.25);
}

}  // namespace
}  // namespace dockbench::lights
