// The studies and layouts end to end: `groundtest`, `layout check|compare|
// ring|fit`, `simulate` and `robustness`.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <regex>
#include <sstream>

#include "../file_tree.h"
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

TEST_F(CliTest, GroundtestWritesItsReportFolder) {
  const std::string out = (dir / "report").string();
  const CliRun r =
      Dockbench({"groundtest", kFixtures + "/groundtest/paper_cases.yaml", "-o", out,
                 "--trials", "20", "--quiet", "--no-plots", "--seed", "5"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("paper metric"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("seed 5"), std::string::npos) << r.err;
  for (const char* f :
       {"report.md", "summary.json", "summary.csv", "trials.csv", "table.tex"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  const auto summary =
      nlohmann::json::parse(std::ifstream(fs::path(out) / "summary.json"));
  EXPECT_EQ(summary["levels"].size(), 3u);
  EXPECT_EQ(summary["seed"], 5);
  EXPECT_EQ(summary["trials_per_level"], 20);
}

// The overrides Python's run_ground_study and check_layout take exist as
// flags too: --noise-levels for the study, --seed for the layout check.
TEST_F(CliTest, TheStudyAndTheLayoutCheckTakeTheOverridesPythonDoes) {
  const std::string study = kFixtures + "/groundtest/paper_cases.yaml";
  const CliRun levels =
      Dockbench({"groundtest", study, "-o", (dir / "levels").string(), "--trials", "5",
                 "--quiet", "--no-plots", "--noise-levels", "0,2"});
  ASSERT_EQ(levels.code, 0) << levels.err;
  EXPECT_NE(levels.err.find("x 2 noise levels x"), std::string::npos) << levels.err;
  const CliRun negative = Dockbench(
      {"groundtest", study, "-o", (dir / "neg").string(), "--noise-levels", "1,-2"});
  EXPECT_EQ(negative.code, 2);
  EXPECT_NE(negative.err.find("--noise-levels: levels must be >= 0"), std::string::npos)
      << negative.err;
  EXPECT_FALSE(fs::exists(dir / "neg"));
  auto check = [&](const std::string& seed, const std::string& out) {
    const CliRun r = Dockbench(
        {"layout", "check", "--layout", kFixtures + "/layouts/ring8_distinguished.yaml",
         "--camera", kCamera, "--envelope",
         kFixtures + "/envelopes/envelope_approach.yaml", "--trials", "4", "--quiet",
         "--no-plots", "--seed", seed, "-o", (dir / out).string()});
    EXPECT_TRUE(r.code == 0 || r.code == 3) << r.err;
    return Slurp(dir / out / "cells.csv");
  };
  const std::string a = check("42", "a"), b = check("42", "b"), c = check("43", "c");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(Slurp(dir / "a" / "report.md").find("seed 42"), std::string::npos);
}

TEST_F(CliTest, GroundtestBadStudyLeavesNoReport) {
  const std::string study =
      Write("study.yaml", "camera: nowhere.yaml\nlayout: x.yaml\ncases: []\n");
  const std::string out = (dir / "report").string();
  const CliRun r = Dockbench({"groundtest", study, "-o", out});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("study.yaml: camera:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nowhere.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, LayoutCheckAndCompare) {
  const std::string camera = kFixtures + "/cameras/pinhole_1280x960_f1000.yaml";
  const std::string envelope =
      Write("env.yaml",
            "distances_m: [3, 12]\nbearings_deg: [0, 20]\ntrials_per_cell: 20\n"
            "requirements: [{range_m: 12, max_position_error_mm: 1000, "
            "max_rotation_error_deg: 90}]\n");
  const std::string out = (dir / "check").string();
  CliRun r = Dockbench({"layout", "check", "--layout", kLayout, "--camera", camera,
                        "--envelope", envelope, "-o", out, "--quiet", "--no-plots"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("PASS"), std::string::npos) << r.out;
  const auto report = nlohmann::json::parse(std::ifstream(fs::path(out) / "report.json"));
  EXPECT_EQ(report["layouts"][0]["cells"].size(), 4u);
  EXPECT_TRUE(report["layouts"][0]["symmetry"]["correspondence_ambiguous"].get<bool>());
  const std::string cmp = (dir / "compare").string();
  r = Dockbench({"layout", "compare", "--layouts", kLayout,
                 kFixtures + "/layouts/ring8_plus_offplane.yaml", "--camera", camera,
                 "--envelope", envelope, "-o", cmp, "--quiet", "--no-plots"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream md(fs::path(cmp) / "report.md");
  const std::string text((std::istreambuf_iterator<char>(md)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("ring8-plus-offplane"), std::string::npos);
  EXPECT_NE(text.find("paper-station"), std::string::npos);
  // Bad input: too few lights, an empty envelope.
  const std::string three = Write("three.yaml",
                                  "landmarks:\n  - {id: 0, position_mm: [0, 1, 0]}\n  - "
                                  "{id: 1, position_mm: [1, 0, 0]}\n"
                                  "  - {id: 2, position_mm: [2, 2, 0]}\n");
  r = Dockbench(
      {"layout", "check", "--layout", three, "--camera", camera, "--envelope", envelope});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("at least 4 landmarks"), std::string::npos) << r.err;
  const std::string empty = Write("empty.yaml", "distances_m: []\n");
  r = Dockbench(
      {"layout", "check", "--layout", kLayout, "--camera", camera, "--envelope", empty});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("envelope is empty"), std::string::npos) << r.err;
  r = Dockbench({"layout", "compare", "--layouts", kLayout, "--camera", camera,
                 "--envelope", envelope});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("at least two layouts"), std::string::npos) << r.err;
}

TEST_F(CliTest, LayoutDesignWritesItsFolderAndALayoutThePoseToolsTake) {
  Write("env.yaml", "distances_m: [3, 6]\nbearings_deg: [0, 20]\ntrials_per_cell: 20\n");
  const std::string spec = Write(
      "spec.yaml", "name: small\ncamera: " + kFixtures +
                       "/cameras/pinhole_1280x960_f1000.yaml\nenvelope: env.yaml\n"
                       "start_layout: " +
                       kFixtures +
                       "/layouts/paper_ring8.yaml\nlights: 8\nplacement: {radius_mm: "
                       "600, max_height_mm: 100}\nmin_spacing_mm: 150\n"
                       "search: {seed: 4, starts: 2, iterations: 5, finalists: 1}\n");
  const std::string out = (dir / "design").string();
  CliRun r = Dockbench({"layout", "design", spec, "-o", out, "--quiet", "--no-plots"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("seed 4"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("start paper-station"), std::string::npos) << r.out;
  for (const char* f : {"report.md", "candidates.csv", "design.json", "best.yaml",
                        "drawing.svg", "check/report.md", "check/cells.csv"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  std::string error;
  const auto best = io::ReadLayoutFile((fs::path(out) / "best.yaml").string(), &error);
  ASSERT_TRUE(best) << error;
  EXPECT_EQ(best->landmarks.size(), 8u);
  const auto design = nlohmann::json::parse(std::ifstream(fs::path(out) / "design.json"));
  EXPECT_EQ(design["seed"], 4);
  EXPECT_EQ(design["ranked"].size(), 2u);
  EXPECT_LT(design["start"]["score"]["symmetry_margin_sigma"].get<double>(), 1e-9);
  // Two cameras: the second's check beside the first's.
  const std::string two = Write(
      "two.yaml", "cameras: [" + kFixtures + "/cameras/pinhole_1280x960_f1000.yaml, " +
                      kFixtures +
                      "/cameras/donn_pool_720x576.yaml]\nenvelope: env.yaml\n"
                      "lights: 6\nplacement: {radius_mm: 600}\nmin_spacing_mm: 150\n"
                      "search: {seed: 4, starts: 1, iterations: 3, finalists: 1}\n");
  r = Dockbench(
      {"layout", "design", two, "-o", (dir / "two").string(), "--quiet", "--no-plots"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "two" / "check-camera2" / "report.md"));
  // Its own folder is replaced on a second run; a spec that cannot be met
  // is one line naming the file and the field, and no folder.
  r = Dockbench({"layout", "design", spec, "-o", out, "--quiet", "--no-plots"});
  EXPECT_EQ(r.code, 0) << r.err;
  const std::string tight = Write(
      "tight.yaml", "camera: " + kFixtures +
                        "/cameras/pinhole_1280x960_f1000.yaml\nenvelope: env.yaml\n"
                        "lights: 30\nplacement: {radius_mm: 600}\nmin_spacing_mm: 200\n");
  const std::string out2 = (dir / "design2").string();
  r = Dockbench({"layout", "design", tight, "-o", out2});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(tight + ": lights: 30 lights do not fit"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out2));
  const std::string nocam = Write("nocam.yaml",
                                  "camera: none.yaml\nenvelope: env.yaml\nlights: 8\n"
                                  "placement: {radius_mm: 600}\n");
  r = Dockbench({"layout", "design", nocam, "-o", out2});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((dir / "none.yaml").string()), std::string::npos) << r.err;
}

// What the design's symmetry margin is for: rendered frames of the built
// pool station are ambiguous without an attitude cue, often with the wrong
// identities; the designed rim's are named right.
TEST_F(CliTest, TheDesignedRimIsNamedWithoutACueWhereTheBuiltOneIsAmbiguous) {
  const std::string camera = kFixtures + "/cameras/donn_pool_720x576.yaml";
  for (const char* name : {"donn_pool_station_drawing", "donn_pool_rim_designed"}) {
    const std::string layout = kFixtures + "/layouts/" + name + ".yaml";
    const std::string frames = (dir / name).string();
    CliRun r = Dockbench({"render", "--camera", camera, "--layout", layout, "--approach",
                          "12,4,3", "--water", "clear", "--seed", "3", "-o", frames});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string csv = (dir / (std::string(name) + ".csv")).string();
    r = Dockbench({"pose", "--quiet", "--camera", camera, "--layout", layout, "--images",
                   frames + "/*.png", "--format", "csv", "-o", csv});
    ASSERT_EQ(r.code, 0) << r.err;
    auto fields = [](const std::string& line) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
      return f;
    };
    std::ifstream in(csv), truth(frames + "/truth_poses.csv");
    std::string line, truth_line;
    std::getline(in, line);
    std::getline(truth, truth_line);
    int ok = 0, ambiguous = 0, rows = 0;
    while (std::getline(in, line) && std::getline(truth, truth_line)) {
      ++rows;
      const auto f = fields(line), t = fields(truth_line);  // yaw, pitch, roll: 7-9, 4-6
      ok += f[1] == "ok";
      ambiguous += f[1] == "ambiguous";
      if (f[1] != "ok") continue;
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(std::stod(f[7 + k]), std::stod(t[4 + k]), 3.0) << name << " " << f[0];
    }
    EXPECT_EQ(rows, 3) << name;
    if (std::string(name) == "donn_pool_station_drawing") {
      EXPECT_EQ(ambiguous, 3) << name;
    } else {
      EXPECT_EQ(ok, 3) << name;
    }
  }
}

TEST_F(CliTest, LayoutReportIsByteIdenticalForAnyThreadCount) {
  const std::string camera = kFixtures + "/cameras/pinhole_1280x960_f1000.yaml";
  const std::string envelope =
      Write("env.yaml",
            "distances_m: [4, 9, 14]\nbearings_deg: [-10, 10]\ntrials_per_cell: 30\n"
            "pointing_jitter_deg: 1\nattitude_prior_sigma_deg: 1\nseed: 11\n");
  std::string text[2];
  for (int i = 0; i < 2; ++i) {
    const std::string out = (dir / ("t" + std::to_string(i))).string();
    const CliRun r = Dockbench({"layout", "check", "--layout", kLayout, "--camera",
                                camera, "--envelope", envelope, "-o", out, "--quiet",
                                "--no-plots", "--threads", i ? "2" : "1"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("seed 11"), std::string::npos) << r.err;
    std::ifstream in(fs::path(out) / "report.json");
    text[i].assign((std::istreambuf_iterator<char>(in)),
                   std::istreambuf_iterator<char>());
  }
  EXPECT_FALSE(text[0].empty());
  EXPECT_EQ(text[0], text[1]);
}

TEST_F(CliTest, GroundtestReportIsByteIdenticalForAnyThreadCount) {
  std::string text[2];
  for (int i = 0; i < 2; ++i) {
    const std::string out = (dir / ("g" + std::to_string(i))).string();
    const CliRun r = Dockbench({"groundtest", kFixtures + "/groundtest/paper_cases.yaml",
                                "-o", out, "--trials", "25", "--quiet", "--no-plots",
                                "--threads", i ? "2" : "1"});
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream in(fs::path(out) / "report.md");
    text[i].assign((std::istreambuf_iterator<char>(in)),
                   std::istreambuf_iterator<char>());
  }
  EXPECT_FALSE(text[0].empty());
  EXPECT_EQ(text[0], text[1]);
}

TEST_F(CliTest, LayoutRingWritesALoadableLayout) {
  const std::string out = (dir / "ring.yaml").string();
  const CliRun r =
      Dockbench({"layout", "ring", "--n", "6", "--radius", "400", "-o", out});
  ASSERT_EQ(r.code, 0) << r.err;
  std::string error;
  const auto l = io::ReadLayoutFile(out, &error);
  ASSERT_TRUE(l) << error;
  EXPECT_EQ(l->landmarks.size(), 6u);
  EXPECT_NEAR(l->landmarks[2].position_in_station_mm.norm(), 400.0, 1e-6);
}

TEST_F(CliTest, SimulateIsDeterministicForASeed) {
  auto run = [&](const char* seed) {
    return Dockbench({"simulate", "--camera", kCamera, "--layout", kLayout,
                      "--pose=10,5,30,0,0,5000", "--sigma", "1", "--seed", seed})
        .out;
  };
  EXPECT_EQ(run("3"), run("3"));
  EXPECT_NE(run("3"), run("4"));
  EXPECT_NE(run("3").find("seed 3"), std::string::npos);
}

// Rendered frames through `dockbench pose --images`: the CSV has a row per
// frame with the pose the renderer used, and the navigation fix.

TEST_F(CliTest, LayoutFitFromRenderedFramesAndBadInput) {
  // A ring with one distinguished light, so that every frame's identities are decided.
  const std::string distinguished = kFixtures + "/layouts/ring8_distinguished.yaml";
  const std::string frames = (dir / "frames").string();
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout", distinguished, "-o",
                       frames, "--approach", "9,4,8"})
                .code,
            0);
  const std::string fitted = (dir / "fitted.yaml").string(),
                    report = (dir / "fit.md").string();
  const CliRun r =
      Dockbench({"layout", "fit", "--camera", kCamera, "--layout", distinguished,
                 "--images", frames, "-o", fitted, "--report", report, "--track"});
  ASSERT_EQ(r.code, 0) << r.err;
  // Rendered from the layout itself: the fit has nothing to move.
  std::string error;
  const auto start = io::ReadLayoutFile(distinguished, &error);
  const auto layout = io::ReadLayoutFile(fitted, &error);
  ASSERT_TRUE(start && layout) << error;
  for (std::size_t i = 0; i < start->landmarks.size(); ++i)
    EXPECT_LT((layout->landmarks[i].position_in_station_mm -
               start->landmarks[i].position_in_station_mm)
                  .norm(),
              5.0);
  std::ifstream md(report);
  const std::string text((std::istreambuf_iterator<char>(md)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| id | start x, y, z (mm) |"), std::string::npos) << text;
  struct Case {
    std::vector<std::string> extra;
    std::string message;
  };
  for (const Case& c : std::vector<Case>{
           {{"--images", (dir / "none").string()}, "no image"},
           {{"--images", frames, "--scale-distance", "1,1,100"},
            "the two light ids must differ"},
           {{"--images", frames, "--scale-distance", "1,99,100"}, "not in the layout"},
           {{"--images", frames, "--camera-output", (dir / "c.yaml").string()},
            "only with --free-intrinsics"},
           {{"--images", frames, "--colour-key", "layout"},
            "does not give one light colour"}}) {
    // ring4.yaml names no colour; the other cases fail before the layout matters.
    std::vector<std::string> args = {"layout",   "fit",
                                     "--camera", kCamera,
                                     "--layout", kFixtures + "/layouts/ring4.yaml",
                                     "-o",       (dir / "bad.yaml").string()};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const CliRun bad = Dockbench(args);
    EXPECT_EQ(bad.code, 2) << c.message << ": " << bad.err;
    EXPECT_NE(bad.err.find(c.message), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(dir / "bad.yaml"));
  }
}

// The second look on a frame of the paper's ring drawn as pool LEDs, one
// of them washed out and combed as on the funnel's rim: the output names the
// light it found where the pose put it; --no-second-look leaves it out.

TEST_F(CliTest, RobustnessTableIsDeterministic) {
  const std::vector<std::string> args = {"robustness",
                                         "--camera",
                                         kCamera,
                                         "--layout",
                                         kFixtures + "/layouts/ring8_distinguished.yaml",
                                         "--trials",
                                         "1",
                                         "--ranges",
                                         "4"};
  const CliRun a = Dockbench(args), b = Dockbench(args);
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out.find("| none | 0 | 100 % |"), std::string::npos) << a.out;
}

// layout check gates a build script: exit 0 when the layout meets the
// envelope's requirements, 3 when it fails one (the report still written), and
// a requirement that covers no distance of the envelope is bad input.
TEST_F(CliTest, LayoutCheckExitsThreeOnFailAndRefusesARequirementOfNoCell) {
  const std::string envelope =
      Write("envelope.yaml",
            "distances_m: [3, 6]\nbearings_deg: [0]\nelevations_deg: [0]\n"
            "trials_per_cell: 20\nseed: 1\nrequirements:\n"
            "  - {range_m: 6, max_position_error_mm: MM, max_rotation_error_deg: 90}\n");
  auto with_mm = [&](const std::string& mm) {
    std::string text = Slurp(envelope);
    text.replace(text.find("MM"), 2, mm);
    return Write("envelope-" + mm + ".yaml", text);
  };
  auto check = [&](const std::string& env, const std::string& out) {
    return Dockbench({"layout", "check", "--layout",
                      kFixtures + "/layouts/ring8_distinguished.yaml", "--camera",
                      kCamera, "--envelope", env, "--quiet", "--no-plots", "-o",
                      (dir / out).string()});
  };
  CliRun r = check(with_mm("100000"), "pass");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(": PASS;"), std::string::npos) << r.out;
  r = check(with_mm("0.001"), "fail");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.out.find(": FAIL ("), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "fail" / "report.md"));
  const std::string far =
      Write("far.yaml", std::regex_replace(Slurp(with_mm("50")), std::regex("range_m: 6"),
                                           "min_range_m: 20, range_m: 50"));
  r = check(far, "far");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("requirements[0]: covers no distance of the envelope (20 to 50 m; "
                       "distances_m 3 to 6 m)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "far"));
}

}  // namespace
}  // namespace dockbench
