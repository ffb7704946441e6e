// The second round of bad input (docs/bad-input.md): duplicate keys, seeds,
// non-finite and absurd values, sizes and counts that would exhaust memory
// or time, and names that would split the one-line error. Each is refused
// with exit 2 and one line naming the cause; nothing is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "../file_tree.h"
#include "cli_run.h"

namespace dockbench {
namespace {

namespace fs = std::filesystem;
const std::string kStudy = kFixtures + "/groundtest/paper_cases.yaml";
const std::string kEnvelope = kFixtures + "/layouts/envelope_approach.yaml";

class BadInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: ctest runs the tests of this file in parallel.
    dir = fs::temp_directory_path() /
          ("dockbench_bad_input_" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::string Edit(const std::string& from_path, const std::string& name,
                   const std::string& pattern, const std::string& replacement) {
    return Write(name,
                 std::regex_replace(Slurp(from_path), std::regex(pattern), replacement));
  }
  fs::path dir;
};

struct Case {
  std::vector<std::string> args;
  std::string expected;
};

TEST_F(BadInputTest, EachIsOneLineNamingTheCauseAndWritesNothing) {
  const std::string out = (dir / "out").string();
  const std::string camera_text = Slurp(kCamera);
  const std::string dup_camera = Write("dup.yaml", camera_text + "image_width: 640\n");
  const std::string tiny_fx = Edit(kCamera, "tiny.yaml", "data: \\[1000, 0, 640, 0, 1000",
                                   "data: [4.9e-324, 0, 640, 0, 1000");
  const std::string huge_camera =
      Edit(Edit(kCamera, "h1.yaml", "image_width: 1280", "image_width: 65000"),
           "huge.yaml", "image_height: 960", "image_height: 65000");
  const std::string dup_jsonl = Write(
      "dup.jsonl", "{\"frame\": \"f\", \"pixels\": {\"1\": [1, 2], \"1\": [3, 4]}}\n");
  const std::string nul_csv =
      Write("nul.csv", std::string("frame,id,u,v\nf,1,1\0x,2\n", 22));
  // The study and envelope name their files relative to themselves: copies beside the
  // fixture's.
  const std::string study_dir = (dir / "gt").string();
  fs::create_directories(dir / "gt");
  auto study = [&](const std::string& name, const std::string& pattern,
                   const std::string& replacement) {
    std::string text =
        std::regex_replace(Slurp(kStudy), std::regex("\\.\\./"), kFixtures + "/");
    text = std::regex_replace(text, std::regex(pattern), replacement);
    const std::string path = study_dir + "/" + name;
    std::ofstream(path) << text;
    return path;
  };
  const std::string study_seed = study("seed.yaml", "\nseed: 2018", "\nseed: 1e23");
  const std::string study_dup =
      study("dupkey.yaml", "\nseed: 2018", "\nseed: 2018\nseed: 7");
  const std::string study_noise = study("noise.yaml", "noise_levels_px: \\[0, 3, 5\\]",
                                        "noise_levels_px: [0, 1e308]");
  const std::string study_near =
      study("near.yaml", "position_mm: \\[99.2, -73.6, 3686.5\\]",
            "position_mm: [0, 0, 1e-300]");
  const std::string big_envelope =
      Write("big_env.yaml",
            "distances_m: {min: 1, max: 15, count: 1000}\nbearings_deg: {min: -30, max: "
            "30, count: 1000}\n"
            "elevations_deg: {min: -15, max: 15, count: 1000}\ntrials_per_cell: 1\n");
  const std::string huge_png = [&] {
    // A 69-byte PNG whose header claims 65535 x 65535.
    const unsigned char bytes[] = {0x89, 'P',  'N', 'G', '\r', '\n', 0x1A, '\n', 0,
                                   0,    0,    13,  'I', 'H',  'D',  'R',  0,    0,
                                   0xFF, 0xFF, 0,   0,   0xFF, 0xFF, 8,    0,    0,
                                   0,    0,    0,   0,   0,    0,    0,    0,    0,
                                   0,    'I',  'E', 'N', 'D',  0xAE, 0x42, 0x60, 0x82};
    return Write("huge.png",
                 std::string(reinterpret_cast<const char*>(bytes), sizeof(bytes)));
  }();
  // A real PNG cut short (libpng complains on stderr unless silenced).
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout", kLayout,
                       "--pose=0,0,0,0,0,5000", "-o", (dir / "frame").string()})
                .code,
            0);
  const std::string truncated_png =
      Write("trunc.png", Slurp(dir / "frame" / "frame00000.png").substr(0, 3000));
  const std::vector<std::string> pose = {"pose", "--camera", kCamera, "--layout",
                                         kLayout};
  auto with = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  const std::vector<Case> cases = {
      // Duplicate keys and entries.
      {with({"pose", "--camera", dup_camera, "--layout", kLayout, "--pixels", kPixels},
            {}),
       "image_width: given twice"},
      {{"groundtest", study_dup, "-o", out}, "seed: given twice"},
      {with(pose, {"--pixels", dup_jsonl}), "key '1' given twice"},
      {with(pose, {"--pixels", nul_csv}), "column 'u': not a number"},
      // Seeds.
      {{"groundtest", kStudy, "--seed", "-1", "-o", out},
       "expected an integer in [0, 2^64 - 1]"},
      {{"groundtest", kStudy, "--seed", "18446744073709551616", "-o", out},
       "expected an integer in [0, 2^64 - 1]"},
      {{"simulate", "--camera", kCamera, "--layout", kLayout, "--pose=0,0,0,0,0,5000",
        "--seed", "1e23"},
       "expected an integer in [0, 2^64 - 1]"},
      {{"groundtest", study_seed, "-o", out},
       "seed: expected an integer in [0, 2^64 - 1], got '1e23'"},
      // Non-finite and absurd values.
      {{"layout", "ring", "--radius", "nan"}, "--radius nan: not a finite number"},
      {{"layout", "ring", "--start=inf", "-o", out}, "not a finite number"},
      {{"calib-air", "--target", "t.yaml", "--images", ".", "-o", out,
        "--uncertainty-distance", "nan"},
       "--uncertainty-distance nan: not a finite number"},
      {{"layout", "ring", "--radius", "1e-300"}, "--radius: must be in [1, 1e6] mm"},
      {with({"pose", "--camera", tiny_fx, "--layout", kLayout, "--pixels", kPixels}, {}),
       "focal lengths below 1 px"},
      {{"groundtest", study_noise, "-o", out},
       "noise_levels_px: sigma must be in [0, 1000] px"},
      {{"groundtest", study_near, "-o", out}, "mm away (expected 1 mm to 100 km)"},
      {{"simulate", "--camera", kCamera, "--layout", kLayout, "--pose=0,0,0,0,0,1e-300"},
       "1 mm to 100 km away"},
      {{"render", "--camera", kCamera, "--layout", kLayout, "--pose=0,0,0,0,0,5000",
        "--surface", "1500", "--ripple", "1e308", "-o", out},
       "ripple at most 100 px"},
      {{"render", "--camera", kCamera, "--layout", kLayout, "--pose=0,0,0,0,0,5000",
        "--ripple", "2", "-o", out},
       "--ripple: needs --surface"},
      // Sizes and counts.
      {with({"pose", "--camera", "/dev/zero", "--layout", kLayout, "--pixels", kPixels},
            {}),
       "not a regular file"},
      {with(pose, {"--image", huge_png}), "65535 x 65535 px, above the limit"},
      {with(pose, {"--image", truncated_png}), "cannot read as an image"},
      {with({"render", "--camera", huge_camera, "--layout", kLayout,
             "--pose=0,0,0,0,0,5000", "-o", out},
            {}),
       "above 100 megapixels"},
      {{"groundtest", kStudy, "--trials", "2000000000", "-o", out},
       "--trials: must be in [1, 1e7]"},
      {{"groundtest", kStudy, "--trials", "5000000", "-o", out}, "more than 20000000"},
      {{"layout", "check", "--layout", kLayout, "--camera", kCamera, "--envelope",
        kEnvelope, "--trials", "1000000", "-o", out},
       "trials_per_cell"},
      {{"layout", "check", "--layout", kLayout, "--camera", kCamera, "--envelope",
        kEnvelope, "--threads", "-3", "-o", out},
       "--threads: must be in [0, 1024]"},
      {{"layout", "check", "--layout", kLayout, "--camera", kCamera, "--envelope",
        big_envelope, "-o", out},
       "cells, more than 100000"},
      {{"calib-compare", kCamera, kCamera, "--step", "0.000001"}, "take a larger --step"},
      {{"layout", "ring", "--n", "1001"}, "--n"},
      // Names that would split the line.
      {with({"pose", "--camera", (dir / "a\nb.yaml").string(), "--layout", kLayout,
             "--pixels", kPixels},
            {}),
       "a\\nb.yaml"},
  };
  for (const auto& c : cases) {
    const CliRun r = Dockbench(c.args);
    EXPECT_EQ(r.code, 2) << c.expected << ": " << r.err;
    EXPECT_EQ(r.err.rfind("dockbench: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos)
        << "'" << r.err << "' lacks '" << c.expected << "'";
    EXPECT_FALSE(fs::exists(out)) << c.expected << ": an output was written";
  }
}

// No successful run writes NaN or infinity: at a noise of 900 px trials
// fail and means do not exist; the report prints n/a and empty fields.
TEST_F(BadInputTest, NoOutputHoldsNanOrInfinity) {
  const std::string out = (dir / "report").string();
  std::string text =
      std::regex_replace(Slurp(kStudy), std::regex("\\.\\./"), kFixtures + "/");
  text = std::regex_replace(text, std::regex("noise_levels_px: \\[0, 3, 5\\]"),
                            "noise_levels_px: [0, 900]");
  const CliRun r = Dockbench({"groundtest", Write("study.yaml", text), "--trials", "3",
                              "--no-plots", "--quiet", "-o", out});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::regex non_finite("(^|[^a-z])(nan|inf|infinity)([^a-z]|$)",
                              std::regex::icase);
  // Lights 1 mm off a line: the bound does not exist (unobservable), printed n/a.
  const std::string line = Write(
      "line.yaml",
      "name: near-line\nlandmarks:\n  - {id: 1, position_mm: [-600, 0, 0]}\n"
      "  - {id: 2, position_mm: [-200, 1, 0]}\n  - {id: 3, position_mm: [200, 0, 0]}\n"
      "  - {id: 4, position_mm: [600, 0, 0]}\n");
  const std::string envelope =
      Write("env.yaml", "distances_m: [5]\ntrials_per_cell: 2\n");
  const std::string layout_out = (dir / "layout").string();
  const CliRun l =
      Dockbench({"layout", "check", "--layout", line, "--camera", kCamera, "--envelope",
                 envelope, "--no-plots", "--quiet", "-o", layout_out});
  ASSERT_EQ(l.code, 0) << l.err;
  EXPECT_NE(Slurp(fs::path(layout_out) / "report.md").find("**Unobservable**"),
            std::string::npos);
  EXPECT_NE(Slurp(fs::path(layout_out) / "report.md").find("n/a"), std::string::npos);
  for (const auto& [name, contents] : Tree(layout_out))
    EXPECT_FALSE(std::regex_search(contents, non_finite)) << name;
  for (const auto& [name, contents] : Tree(out))
    EXPECT_FALSE(std::regex_search(contents, non_finite)) << name;
  const CliRun p =
      Dockbench({"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", kPixels,
                 "--format", "csv", "--pixel-sigma", "0.5"});
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_FALSE(std::regex_search(p.out, non_finite));
}

// Garbage pixels are not a pose: eight random pixels are inconsistent_fit.
TEST_F(BadInputTest, RandomPixelsAreAnInconsistentFit) {
  std::string csv = "frame,id,u,v\n";
  const double u[8] = {101, 1180, 640, 13, 900, 333, 1270, 500},
               v[8] = {50, 900, 20, 700, 480, 60, 300, 950};
  for (int i = 0; i < 8; ++i)
    csv += "f," + std::to_string(i) + "," + std::to_string(u[i]) + "," +
           std::to_string(v[i]) + "\n";
  const CliRun r = Dockbench({"pose", "--camera", kCamera, "--layout", kLayout,
                              "--pixels", Write("random.csv", csv)});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"status\":\"inconsistent_fit\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("chi-square"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace dockbench
