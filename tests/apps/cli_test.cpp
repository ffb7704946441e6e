// The `dockbench` command line end to end, through RunDockbench: what every
// subcommand shares (help, one-line errors).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "cli_fixture.h"
#include "cli_run.h"
#include "dockbench/calib/detect.h"
#include "dockbench/io/camera_io.h"
#include "dockbench/io/image_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/pose/euler.h"
#include "dockbench/pose/layout.h"
#include "dockbench/pose/synthetic.h"
#include "dockbench/render/target.h"
#include "drawn_lights.h"

namespace dockbench {
namespace {

namespace fs = std::filesystem;

TEST_F(CliTest, HelpOnEverySubcommand) {
  for (const char* sub : {"pose", "simulate", "groundtest", "layout", "calib-air",
                          "calib-water", "calib-compare", "render", "robustness"}) {
    const CliRun r = Dockbench({sub, "--help"});
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
    EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
  }
}

struct BadCase {
  std::vector<std::string> args;
  std::string expected;
};

// --oscillation 0: the trajectory's line itself, straight (no sway, heave or
// turn), at the same times as the oscillating one.
TEST_F(CliTest, RenderOscillationZeroIsAStraightApproach) {
  const std::string straight = (dir / "straight").string(),
                    moving = (dir / "moving").string();
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout", kLayout, "--trajectory",
                       "3,2,1,5", "--oscillation", "0", "-o", straight})
                .code,
            0);
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout", kLayout, "--trajectory",
                       "3,2,1,5", "-o", moving})
                .code,
            0);
  auto rows = [](const std::string& folder) {
    std::ifstream in(folder + "/truth_poses.csv");
    std::string line;
    std::getline(in, line);  // frame,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg,time_s
    std::vector<std::vector<double>> out;
    while (std::getline(in, line)) {
      std::stringstream cells(line.substr(line.find(',') + 1));
      std::vector<double> row;
      for (std::string cell; std::getline(cells, cell, ',');)
        row.push_back(std::stod(cell));
      out.push_back(row);
    }
    return out;
  };
  const auto a = rows(straight), b = rows(moving);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 5u);
  double moved = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i][0], a[0][0]);                          // x_mm
    EXPECT_EQ(a[i][1], a[0][1]);                          // y_mm
    for (int k = 3; k < 6; ++k) EXPECT_EQ(a[i][k], 0.0);  // yaw, pitch, roll
    EXPECT_EQ(a[i][6], b[i][6]);                          // time_s
    moved = std::max(moved, std::abs(b[i][0] - b[0][0]));
  }
  EXPECT_GT(moved, 1.0);  // the default oscillates
}

TEST_F(CliTest, BadInputIsOneLineNamingTheCause) {
  const std::string bad_yaml = Write("bad.yaml", "camera_matrix: [1, 2\n");
  const std::string unknown_id = Write("unknown.csv", "frame,id,u,v\nf,9,1,2\n");
  const std::string out = (dir / "never.json").string();
  const std::vector<BadCase> cases = {
      {{}, "A subcommand is required"},
      {{"pose"}, "--camera is required"},
      {{"pose", "--camera", "/no/such.yaml", "--layout", kLayout, "--pixels", kPixels},
       "/no/such.yaml"},
      {{"pose", "--camera", bad_yaml, "--layout", kLayout, "--pixels", kPixels},
       "malformed YAML"},
      {{"pose", "--camera", kCamera, "--layout", bad_yaml, "--pixels", kPixels},
       "bad.yaml"},
      {{"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", unknown_id, "-o",
        out},
       "landmark id 9 is not in layout"},
      {{"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", kPixels, "--loss",
        "l1"},
       "--loss"},
      {{"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", kPixels, "--solver",
        "p3p"},
       "--solver"},
      {{"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", kPixels,
        "--attitude-prior", "0,0,-1"},
       "sigma_deg"},
      {{"simulate", "--camera", kCamera, "--layout", kLayout, "--pose=1,2,3"},
       "expected YAW"},
  };
  for (const auto& c : cases) {
    const CliRun r = Dockbench(c.args);
    EXPECT_NE(r.code, 0) << c.expected;
    EXPECT_EQ(r.err.rfind("dockbench: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos)
        << "'" << r.err << "' lacks '" << c.expected << "'";
  }
  EXPECT_FALSE(fs::exists(out)) << "a failed run left an output file";
}

}  // namespace
}  // namespace dockbench
