// The bundled cameras and layouts the tests use (fixtures/), read through
// the product's own readers (a fixture that does not read is a test
// failure, not a crash), and a scratch folder per test.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "dockbench/io/camera_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/synthetic.h"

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

// The station in front of the camera, slightly turned, as the image
// pipeline's tests render it (yaw 8, pitch -5 deg, the given roll).
inline Rigid3d FrontPose(double range_mm, double roll_deg = 5.0) {
  return MakeCamFromStation({8.0, -5.0, roll_deg}, {150.0, -100.0, range_mm});
}

// A fresh, empty folder under the system's temporary one, named after the
// running test and the process (parallel ctest runs do not collide).
inline std::filesystem::path ScratchDir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      (prefix + "_" + info->name() + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace dockbench::test_fixtures
