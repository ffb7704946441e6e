// One rendered frame through the lights pipeline, for the tests of the
// libraries that link lights/ and render/ (fixtures.h has the rest).
#pragma once

#include <gtest/gtest.h>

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

}  // namespace dockbench::test_fixtures
