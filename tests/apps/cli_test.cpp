// The `dockbench` command line end to end, through RunDockbench: what every
// subcommand shares (help, one-line errors).
#include <gtest/gtest.h>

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
