// Random test data that every build draws alike: a seed per test from its
// name, and draws in a stated order.
//
// A call's arguments are evaluated in an unspecified order (gcc and clang
// differ), so f(u(rng), u(rng)) gives other data in the Release and the
// sanitized build. Braced lists are evaluated left to right: draw into one
// (Eigen::Vector3d{u(rng), ...}, PoseFrom({{...}, {...}})) or one per
// statement.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>

#include "dockbench/io/seed.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/rigid3.h"
#include "dockbench/pose/synthetic.h"

namespace dockbench::test_random {

// The current test's seed, from "Suite.Name" and an optional salt (for a
// test that keeps two independent streams). SeedFromName is the same on
// every compiler and standard library; std::hash is not.
inline std::uint64_t TestSeed(const std::string& salt = "") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name() +
                           (salt.empty() ? "" : "/" + salt);
  return SeedFromName(name.c_str());
}

inline std::mt19937_64 TestRng(const std::string& salt = "") {
  return std::mt19937_64(TestSeed(salt));
}

// A pose from angles and a translation drawn in one braced list.
struct PoseDraw {
  YawPitchRollDeg angles;
  Eigen::Vector3d t_cam_station_mm;
};
inline Rigid3d PoseFrom(const PoseDraw& d) {
  return MakeCamFromStation(d.angles, d.t_cam_station_mm);
}

}  // namespace dockbench::test_random
