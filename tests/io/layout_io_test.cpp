// Layout files (io/layout_io.h): round trips that keep every digit and
// quote what needs it, each bad field refused by name, the bundled fixture.
#include "dockbench/io/layout_io.h"

#include <gtest/gtest.h>

#include "dockbench/pose/layout.h"

namespace dockbench::io {
namespace {

TEST(LayoutIo, YamlRoundTrip) {
  Layout l = MakePaperStationLayout();
  l.landmarks[3].group = "marker";
  l.landmarks.push_back({42, {0, 0, -150}, "white", "centre"});
  std::string error;
  const auto back = ParseLayoutYaml(LayoutToYaml(l), "mem", &error);
  ASSERT_TRUE(back) << error;
  ASSERT_EQ(back->landmarks.size(), 9u);
  EXPECT_EQ(back->landmarks[8].id, 42);
  EXPECT_EQ(back->landmarks[8].colour, "white");
  EXPECT_EQ(back->landmarks[3].group, "marker");
  EXPECT_TRUE(
      back->landmarks[8].position_in_station_mm.isApprox(Eigen::Vector3d(0, 0, -150)));
  EXPECT_FALSE(FitLayoutPlane(back->Positions()).planar);
}

// Found by fuzz_layout: attributes that need quoting, and positions that
// must survive the round trip digit for digit.
TEST(LayoutIo, YamlRoundTripQuotesAndKeepsEveryDigit) {
  Layout l = MakePaperStationLayout();
  l.name = "a: b # c";
  l.landmarks[0].colour = "blue\n- id: 4";
  l.landmarks[1].group = "[rim]";
  l.landmarks[2].position_in_station_mm.x() = 1.0 / 3.0;
  std::string error;
  const auto back = ParseLayoutYaml(LayoutToYaml(l), "mem", &error);
  ASSERT_TRUE(back) << error << "\n" << LayoutToYaml(l);
  EXPECT_EQ(back->name, l.name);
  EXPECT_EQ(back->landmarks[0].colour, l.landmarks[0].colour);
  EXPECT_EQ(back->landmarks[1].group, "[rim]");
  for (std::size_t i = 0; i < l.landmarks.size(); ++i)
    EXPECT_EQ(back->landmarks[i].position_in_station_mm,
              l.landmarks[i].position_in_station_mm);
}

TEST(LayoutIo, BadFilesNameTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"landmarks: [", "malformed YAML"},
      {"name: x", "landmarks: missing"},
      {"landmarks: 3", "landmarks: expected a list"},
      {"landmarks:\n  - {position_mm: [0, 0, 0]}", "landmarks[0].id: missing"},
      {"landmarks:\n  - {id: 0, position_mm: [0, 0]}",
       "landmarks[0].position_mm: expected [x, y, z]"},
      {"landmarks:\n  - {id: 0, position_mm: [0, .nan, 0]}", "must be finite"},
      {"landmarks:\n  - {id: 0, position_mm: [0, 1, 0]}\n  - {id: 1, position_mm: [1, 0, "
       "0]}\n"
       "  - {id: 2, position_mm: [2, 0, 0]}",
       "at least 4 landmarks"},
      {"landmarks:\n  - {id: 0, position_mm: [0, 1, 0]}\n  - {id: 0, position_mm: [1, 0, "
       "0]}\n"
       "  - {id: 2, position_mm: [2, 0, 0]}\n  - {id: 3, position_mm: [3, 3, 0]}",
       "duplicate id 0"},
      {"landmarks:\n  - {id: 0, position_mm: [1, 0, 0]}\n  - {id: 1, position_mm: [1, 0, "
       "0]}\n"
       "  - {id: 2, position_mm: [2, 0, 0]}\n  - {id: 3, position_mm: [3, 3, 0]}",
       "coincide"},
      {"landmarks:\n  - {id: 0, position_mm: [0, 0, 0]}\n  - {id: 1, position_mm: [1, 1, "
       "1]}\n"
       "  - {id: 2, position_mm: [2, 2, 2]}\n  - {id: 3, position_mm: [3, 3, 3]}",
       "one line"},
      {"nmae: x\nlandmarks: []", "nmae: unknown field (known: name, landmarks)"},
      {"landmarks:\n  - {id: 0, position_mm: [0, 0, 0], color: red}",
       "landmarks[0].color: unknown field"},
      {"landmarks:\n  - {id: 0, position_mm: [1e9, 0, 0]}", "beyond 10 km"},
      {"landmarks:\n  - {id: 0, position_mm: [0, 0, 0], emission_half_angle_deg: 0}",
       "emission_half_angle_deg: must be in (0, 180]"},
      {"landmarks:\n  - {id: x, position_mm: [0, 0, 0]}",
       "landmarks[0].id: expected an integer"},
      {"landmarks:\n  - {id: 0, position_mm: [0, 0, zz]}",
       "position_mm[2]: expected a number"},
  };
  for (const auto& [text, expected] : cases) {
    std::string error;
    EXPECT_FALSE(ParseLayoutYaml(text, "layout.yaml", &error)) << text;
    EXPECT_NE(error.find("layout.yaml"), std::string::npos) << error;
    EXPECT_NE(error.find(expected), std::string::npos)
        << "'" << error << "' lacks '" << expected << "'";
  }
}

TEST(LayoutIo, BundledFixtureLoads) {
  std::string error;
  const auto l = ReadLayoutFile(
      std::string(DOCKBENCH_FIXTURES_DIR) + "/layouts/paper_ring8.yaml", &error);
  ASSERT_TRUE(l) << error;
  EXPECT_EQ(l->landmarks.size(), 8u);
  const Layout expected = MakePaperStationLayout();
  for (std::size_t i = 0; i < 8; ++i)
    EXPECT_TRUE(l->landmarks[i].position_in_station_mm.isApprox(
        expected.landmarks[i].position_in_station_mm, 1e-9));
}

}  // namespace
}  // namespace dockbench::io
