// The design problems the layout design tests share (design_test.cpp,
// design_search_test.cpp): the stated pinhole camera, a nine-cell envelope
// and a spec body made into a problem.
#pragma once

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "dockbench/io/file_util.h"
#include "dockbench/layout/design_spec.h"
#include "test_layouts.h"

namespace dockbench::layout::design_problems {

using test_layouts::kFixtures;

inline std::string Text(const std::string& path) {
  std::string error;
  const auto t = io::ReadTextFile(path, &error);
  EXPECT_TRUE(t) << error;
  return t.value_or("");
}

// 3 to 9 m, three bearings: nine cells where a 600 mm ring fits the image
// of the 1280 x 960, f = 1000 px camera.
inline const char* kEnvelope = R"(distances_m: {min: 3, max: 9, count: 3}
bearings_deg: [-20, 0, 20]
pixel_sigma_px: 1.0
pointing_jitter_deg: 1.0
trials_per_cell: 40
seed: 3
)";

inline std::string Spec(const std::string& body) {
  return "camera: cam.yaml\nenvelope: env.yaml\n" + body;
}

inline std::optional<DesignProblem> Problem(const std::string& body, std::string* error,
                                            const std::string& envelope = kEnvelope) {
  return ParseDesignProblem(Spec(body), "spec.yaml",
                            {Text(kFixtures + "/cameras/pinhole_1280x960_f1000.yaml")},
                            envelope, "", error);
}

inline const char* kRaised = R"(lights: 8
placement: {radius_mm: {min: 300, max: 600}, max_height_mm: 250}
min_spacing_mm: 150
search: {seed: 5, starts: 4, iterations: 12, finalists: 2, finalist_trials: 60}
)";

}  // namespace dockbench::layout::design_problems
