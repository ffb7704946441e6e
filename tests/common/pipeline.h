// One rendered frame through the lights pipeline, for the tests of the
// libraries that link lights/ and render/ (fixtures.h has the rest).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dockbench/lights/frame.h"
#include "dockbench/render/render.h"
#include "fixtures.h"

namespace dockbench::test_fixtures {

// A new pipeline on the fixture camera, options as given, on one frame.
inline lights::FrameResult RunPipeline(const Layout& layout,
                                       const render::RenderedFrame& f,
                                       lights::FramePipelineOptions o = {}) {
  std::string error;
  auto p = lights::FramePipeline::Create(FixtureCamera(), layout, o, &error);
  EXPECT_TRUE(p) << error;
  return p ? p->Process(f.image) : lights::FrameResult{};
}

// The blob whose centroid is nearest px; nullptr when there is none.
inline const lights::Blob* NearestBlob(const std::vector<lights::Blob>& blobs,
                                       const Eigen::Vector2d& px) {
  const lights::Blob* nearest = nullptr;
  for (const lights::Blob& b : blobs)
    if (!nearest || (b.centroid_px - px).norm() < (nearest->centroid_px - px).norm())
      nearest = &b;
  return nearest;
}

// Rendered centres' errors split into their noise and a bias of where the
// light falls: each pose rendered twice with other seeds and detected; the
// noise is the scatter between the two, the bias what the error has beyond
// it. Whole lights within 1 px of the truth in both; per axis.
struct SeedPairErrors {
  double e2 = 0.0, noise2 = 0.0, s2 = 0.0;
  int n = 0;  // axes
  void Add(const render::RenderedFrame& f, const lights::LightDetection& d,
           const lights::LightDetection& h) {
    for (const render::RenderedLight& l : f.lights) {
      if (!l.visible()) continue;
      const lights::Blob* a = NearestBlob(d.blobs, l.pixel);
      const lights::Blob* b = NearestBlob(h.blobs, l.pixel);
      if (!a || !b || a->border_cut || (a->centroid_px - l.pixel).norm() > 1.0 ||
          (b->centroid_px - l.pixel).norm() > 1.0)
        continue;
      e2 += (a->centroid_px - l.pixel).squaredNorm();
      noise2 += 0.5 * (a->centroid_px - b->centroid_px).squaredNorm();
      s2 += 2.0 * a->centroid_sigma_px * a->centroid_sigma_px;
      n += 2;
    }
  }
  double Error() const { return std::sqrt(e2 / n); }
  double Noise() const { return std::sqrt(noise2 / n); }
  double Bias() const { return std::sqrt(std::max(0.0, e2 - noise2) / n); }
  double Stated() const { return std::sqrt(s2 / n); }
};

}  // namespace dockbench::test_fixtures
