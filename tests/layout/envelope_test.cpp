// Envelope files (layout/envelope.h): each bad field refused by name, the
// bundled approach envelope.
#include "dockbench/layout/envelope.h"

#include <gtest/gtest.h>

#include "test_layouts.h"

namespace dockbench::layout {
namespace {

using test_layouts::kFixtures;

TEST(Envelope, BadFilesNameTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bearings_deg: [0]", "distances_m: missing"},
      {"distances_m: []", "distances_m: the envelope is empty"},
      {"distances_m: [5, -1]", "distances must be positive"},
      {"distances_m: {min: 5, max: 1, count: 3}", "max is below min"},
      {"distances_m: [5]\nbearings_deg: [95]", "bearings_deg"},
      {"distances_m: [5]\nwater: [{name: mud, attenuation_per_m: 40}]",
       "water[0].attenuation_per_m: not physical"},
      {"distances_m: [5]\nwater: [{name: mud, attenuation_per_m: -1}]", "not physical"},
      {"distances_m: [5]\npixel_sigma_px: 0", "pixel_sigma_px: must be positive"},
      {"distances_m: [5]\nrequirements: [{range_m: 5}]",
       "requirements[0].max_position_error_mm: missing"},
      {"distances_m: [5]\nrequirements: [{range_m: 5, max_position_error_mm: 1, "
       "max_rotation_error_deg: 1, confidence: 2}]",
       "confidence: must be in (0, 1)"},
      {"distances_m: [5", "malformed YAML"},
      {"distance_m: [5]", "distance_m: unknown field"},
      {"distances_m: [5]\nlight: {diameter: 3}", "light.diameter: unknown field"},
      {"distances_m: [1e6]", "distances above 10 km"},
      {"distances_m: {min: 1, max: 5, count: 100000}", "count: must be in [1, 1000]"},
  };
  for (const auto& [text, expected] : cases) {
    std::string error;
    EXPECT_FALSE(ParseEnvelopeYaml(text, "env.yaml", &error)) << text;
    EXPECT_NE(error.find("env.yaml"), std::string::npos) << error;
    EXPECT_NE(error.find(expected), std::string::npos)
        << "'" << error << "' lacks '" << expected << "'";
  }
  std::string error;
  const auto ok =
      ReadEnvelopeFile(kFixtures + "/envelopes/envelope_approach.yaml", &error);
  ASSERT_TRUE(ok) << error;
  EXPECT_EQ(ok->NumCells(), 15 * 5 * 3);
  EXPECT_EQ(ok->requirements.size(), 2u);
}

}  // namespace
}  // namespace dockbench::layout
