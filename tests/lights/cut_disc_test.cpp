// A light cut by the image's edge: its centre from the circle through the
// outline's uncut part (lights/src/cut_disc.h), against the renderer's truth.
#include "cut_disc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dockbench/lights/detect.h"
#include "dockbench/pose/synthetic.h"
#include "dockbench/render/render.h"
#include "fixtures.h"
#include "pipeline.h"

namespace dockbench::lights {
namespace {

using test_fixtures::FixtureCamera;
using test_fixtures::FixtureLayout;
using test_fixtures::NearestBlob;

// A digital disc cut by a straight edge at every offset from half its
// radius inside to half outside: the circle's centre to the digitisation's
// few tenths of a pixel (0.33 measured), within three of its sigmas.
TEST(CutDisc, TheCircleThroughTheUncutOutlineIsTheDiscs) {
  for (double centre_u = -4.0; centre_u <= 4.0; centre_u += 0.37) {
    const double radius = 8.3, centre_v = 20.4;
    cv::Mat labels(40, 30, CV_32S, cv::Scalar(0));
    for (int r = 0; r < labels.rows; ++r)
      for (int c = 0; c < labels.cols; ++c)
        if (std::hypot(c - centre_u, r - centre_v) <= radius) labels.at<int>(r, c) = 1;
    internal::CutEdges edges;
    edges.left = true;
    edges.u = -0.5;
    int left = labels.cols, right = 0, top = labels.rows, bottom = 0;
    for (int r = 0; r < labels.rows; ++r)
      for (int c = 0; c < labels.cols; ++c)
        if (labels.at<int>(r, c) == 1) {
          left = std::min(left, c), right = std::max(right, c);
          top = std::min(top, r), bottom = std::max(bottom, r);
        }
    const cv::Rect box(left, top, right - left + 1, bottom - top + 1);
    const internal::CutDiscFit fit = internal::FitCutDisc(labels, 1, box, edges);
    ASSERT_TRUE(fit.ok) << centre_u;
    EXPECT_NEAR(fit.centre_px.x(), centre_u, 0.4) << centre_u;
    EXPECT_NEAR(fit.centre_px.y(), centre_v, 0.4) << centre_u;
    EXPECT_LE(std::abs(fit.centre_px.x() - centre_u), 3.0 * fit.sigma_px.x()) << centre_u;
    EXPECT_NEAR(fit.radius_px, radius, 0.6) << centre_u;
  }
}

// Rendered lights (the renderer's disc through its PSF, its sensor noise)
// crossing the image's right edge, their centres from 10 px inside it to 9
// px beyond: where the circle holds (centres up to 0.4 of the light's radius
// beyond the edge) the error's RMS is 0.55 of the stated sigma's, which is
// conservative by the outline's digitisation floor (without it a hard-edged
// digital disc, above, erred by 1.7 of its sigma); beyond that a cap is
// stated to about its length along the edge, which no error exceeds by 2.5
// times. The cut blob's centroid had been off by up to 4 px at a quarter
// of a pixel's sigma.
TEST(CutDisc, ARenderedLightCutByTheEdgeIsStatedAtItsError) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  double e2 = 0.0, s2 = 0.0;
  int discs = 0, caps = 0;
  for (int step = 0; step < 40; ++step) {
    const double x_mm = 1340.0 + 2.5 * step;
    const Rigid3d truth = MakeCamFromStation({5.0, -3.0, 10.0}, {x_mm, -100.0, 3000.0});
    render::RenderOptions ro;
    ro.seed = 100 + step;
    const render::RenderedFrame f =
        render::RenderStation(FixtureCamera(), layout, truth, ro);
    const render::RenderedLight& light = f.lights[0];
    const LightDetection d = DetectLights(f.image, DetectorOptions{});
    const Blob* b = NearestBlob(d.blobs, light.pixel);
    if (!b || !b->border_cut) continue;
    const Eigen::Vector2d e = b->centroid_px - light.pixel;
    const double beyond_px = light.pixel.x() - (f.image.cols - 0.5);
    EXPECT_LE(e.cwiseAbs().maxCoeff(), 2.5 * b->centroid_sigma_px)
        << "centre " << beyond_px << " px beyond the edge, area " << b->area_px;
    if (beyond_px <= 0.4 * light.radius_px) {
      e2 += e.squaredNorm();
      s2 += 2.0 * b->centroid_sigma_px * b->centroid_sigma_px;
      ++discs;
    } else {
      ++caps;
    }
  }
  ASSERT_GE(discs, 15);
  ASSERT_GE(caps, 4);
  const double ratio = std::sqrt(e2 / s2);
  std::printf("cut discs: %d, rms error / rms sigma %.2f; caps %d\n", discs, ratio, caps);
  EXPECT_GT(ratio, 0.4);
  EXPECT_LT(ratio, 1.0);
}

}  // namespace
}  // namespace dockbench::lights
