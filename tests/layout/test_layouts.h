// Layouts and envelopes the layout library's tests share.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "dockbench/io/layout_io.h"
#include "dockbench/layout/envelope.h"
#include "dockbench/pose/layout.h"

namespace dockbench::layout::test_layouts {

inline const std::string kFixtures = DOCKBENCH_FIXTURES_DIR;

inline Layout Load(const std::string& name) {
  std::string error;
  auto l = io::ReadLayoutFile(kFixtures + "/layouts/" + name, &error);
  EXPECT_TRUE(l) << error;
  return *l;
}

inline Envelope OneCell(double distance_m, double sigma_px, int trials) {
  Envelope e;
  e.distances_m = {distance_m};
  e.bearings_deg = {10.0};
  e.elevations_deg = {5.0};
  e.pixel_sigma_px = sigma_px;
  e.trials_per_cell = trials;
  e.water = {{"clear", 0.05}};
  return e;
}

}  // namespace dockbench::layout::test_layouts
