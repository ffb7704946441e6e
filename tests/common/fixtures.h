// The bundled cameras and layouts the lights tests use (fixtures/), read
// through the product's own readers; a fixture that does not read is a
// test failure, not a crash.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "dockbench/io/camera_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/pose/layout.h"

namespace dockbench::test_fixtures {

// fixtures/cameras/<name>.yaml
inline CameraModel FixtureCamera(const std::string& name = "synthetic_1280x960") {
  std::string error;
  const auto c = io::ReadCameraFile(
      std::string(DOCKBENCH_FIXTURES_DIR) + "/cameras/" + name + ".yaml", &error);
  EXPECT_TRUE(c) << error;
  return c ? *c : CameraModel{};
}

// fixtures/layouts/<name>.yaml
inline Layout FixtureLayout(const std::string& name) {
  std::string error;
  const auto l = io::ReadLayoutFile(
      std::string(DOCKBENCH_FIXTURES_DIR) + "/layouts/" + name + ".yaml", &error);
  EXPECT_TRUE(l) << error;
  return l ? *l : Layout{};
}

}  // namespace dockbench::test_fixtures
