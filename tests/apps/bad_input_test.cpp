// The second round of bad input (docs/bad-input.md): duplicate keys, seeds,
// non-finite and absurd values, sizes and counts that would exhaust memory
// or time, and names that would split the one-line error. Each is refused
// with exit 2 and one line naming the cause; nothing is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <sstream>

#include "../file_tree.h"
#include "cli_run.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/io/observations_io.h"

namespace dockbench {
namespace {

namespace fs = std::filesystem;
const std::string kStudy = kFixtures + "/groundtest/paper_cases.yaml";
const std::string kEnvelope = kFixtures + "/envelopes/envelope_approach.yaml";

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
       "noise_levels_px: sigma must be 0 or in [1e-06, 1000] px"},
      {{"groundtest", study_near, "-o", out}, "mm away (expected 1 mm to 100 km)"},
      {{"simulate", "--camera", kCamera, "--layout", kLayout, "--pose=0,0,0,0,0,1e-300"},
       "1 mm to 100 km away"},
      {{"render", "--camera", kCamera, "--layout", kLayout, "--pose=0,0,0,0,0,5000",
        "--surface", "1500", "--ripple", "1e308", "-o", out},
       "ripple at most 100 px"},
      {{"render", "--camera", kCamera, "--layout", kLayout, "--pose=0,0,0,0,0,5000",
        "--ripple", "2", "-o", out},
       "--ripple: needs --surface"},
      {{"render", "--camera", kCamera, "--layout", kLayout, "--pose=0,0,0,0,0,5000",
        "--buffeting", "0.1,1", "-o", out},
       "--buffeting: needs --trajectory"},
      {{"render", "--camera", kCamera, "--layout", kLayout, "--trajectory", "3,2,1,5",
        "--buffeting", "0.1,-1", "-o", out},
       "--buffeting: buffeting_angular_deg_s2: in [0, 10] deg/s^2"},
      {{"render", "--camera", kCamera, "--layout", kLayout, "--pose=0,0,0,0,0,5000",
        "--oscillation", "0", "-o", out},
       "--oscillation: needs --trajectory"},
      {{"render", "--camera", kCamera, "--layout", kLayout, "--trajectory", "3,2,1,5",
        "--oscillation", "11", "-o", out},
       "--oscillation: a scale in [0, 10]"},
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

// A JSON output's text parses, and its strings are valid UTF-8 (a parse
// would throw otherwise).
nlohmann::json ParsesAsJson(const std::string& text) {
  return nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/true);
}

// Linux names are bytes: a Latin-1 file, layout, case or camera name is valid
// input. JSON outputs write its invalid bytes as U+FFFD (said once on
// stderr), the others keep it byte-exact; no command ends in an exception.
TEST_F(BadInputTest, NamesThatAreNotUtf8AreWrittenNotACrash) {
  const std::string latin1 = "caf\xe9";  // "café" in Latin-1: not UTF-8
  const std::string replaced = "caf\xef\xbf\xbd";
  const fs::path frames = dir / "frames";
  const std::string distinguished = kFixtures + "/layouts/ring8_distinguished.yaml";
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout", distinguished,
                       "--pose=0,0,0,0,0,5000", "-o", frames.string()})
                .code,
            0);
  fs::create_directories(dir / "latin");
  fs::copy_file(frames / "frame00000.png", dir / "latin" / (latin1 + ".png"));
  const std::string camera = (dir / (latin1 + ".yaml")).string();
  fs::copy_file(kCamera, camera);
  // pose on a folder whose image is so named, with a camera so named.
  CliRun r = Dockbench({"pose", "--camera", camera, "--layout", distinguished, "--images",
                        (dir / "latin").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json frame = ParsesAsJson(r.out);
  EXPECT_EQ(frame["status"], "ok") << r.out.substr(0, 300);
  EXPECT_NE(frame["frame"].get<std::string>().find(replaced), std::string::npos);
  EXPECT_NE(r.err.find("is not UTF-8"), std::string::npos) << r.err;
  // CSV keeps the name byte-exact.
  r = Dockbench({"pose", "--camera", camera, "--layout", kLayout, "--images",
                 (dir / "latin").string(), "--format", "csv"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(latin1 + ".png"), std::string::npos);
  // Pixel frames so named.
  std::string renamed;
  {
    std::istringstream in(Slurp(kPixels));
    bool header = false;
    for (std::string line; std::getline(in, line);) {
      const bool row = header && !line.empty() && line[0] != '#';
      header = header || line.rfind("frame", 0) == 0;
      renamed += (row ? latin1 : "") + line + "\n";
    }
  }
  const std::string pixels = Write("pixels.csv", renamed);
  r = Dockbench({"pose", "--camera", kCamera, "--layout", kLayout, "--pixels", pixels});
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) ParsesAsJson(line);
  // calib-compare names both cameras in its JSON.
  r = Dockbench({"calib-compare", camera, kCamera, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(
      ParsesAsJson(r.out)["first"].get<std::string>().find(replaced) != std::string::npos,
      true);
  // A layout named so, in layout check's report.json.
  const std::string layout =
      Edit(kLayout, "latin-layout.yaml", "\nname: [^\n]*", "\nname: \"" + latin1 + "\"");
  const std::string envelope = Write(
      "env.yaml",
      "distances_m: [3]\nbearings_deg: [0]\nelevations_deg: [0]\ntrials_per_cell: 2\n"
      "seed: 1\n");
  r = Dockbench({"layout", "check", "--layout", layout, "--camera", kCamera, "--envelope",
                 envelope, "--no-plots", "--quiet", "-o", (dir / "check").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  ParsesAsJson(Slurp(dir / "check" / "report.json"));
  // A study case so named, in groundtest's JSON.
  std::string study = Slurp(kStudy);
  study = std::regex_replace(study, std::regex("\ncamera: \\.\\./"),
                             "\ncamera: " + kFixtures + "/");
  study = std::regex_replace(study, std::regex("\nlayout: \\.\\./"),
                             "\nlayout: " + kFixtures + "/");
  study =
      std::regex_replace(study, std::regex("- id: a\n"), "- id: \"" + latin1 + "\"\n");
  const std::string study_path = Write("study.yaml", study);
  r = Dockbench({"groundtest", study_path, "--trials", "2", "--no-plots", "--quiet", "-o",
                 (dir / "gt").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  ParsesAsJson(Slurp(dir / "gt" / "summary.json"));
  // calib-air's JSON report lists its views by file name.
  fs::create_directories(dir / "views");
  int k = 0;
  for (const char* v : {"left01.jpg", "left02.jpg", "left03.jpg", "left04.jpg"})
    fs::copy_file(kFixtures + "/calib/opencv-left/" + v,
                  dir / "views" / (latin1 + std::to_string(k++) + ".jpg"));
  r = Dockbench({"calib-air", "--target", kFixtures + "/calib/opencv-left/target.yaml",
                 "--images", (dir / "views").string(), "--quiet", "-o",
                 (dir / "cam.yaml").string(), "--json", (dir / "cam.json").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  ParsesAsJson(Slurp(dir / "cam.json"));
}

// A link loop (or a dangling link) inside an --images folder is one
// unreadable frame, never an uncaught exception: pose gives its row
// invalid_image and layout fit counts it, and both go on; calib-air names it.
TEST_F(BadInputTest, ALinkLoopInAnImagesFolderIsOneUnreadableFrame) {
  const fs::path frames = dir / "frames";
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout",
                       kFixtures + "/layouts/ring8_distinguished.yaml", "-o",
                       frames.string(), "--approach", "9,4,6"})
                .code,
            0);
  fs::create_symlink("b.png", frames / "a.png");
  fs::create_symlink("a.png", frames / "b.png");
  fs::create_symlink("missing.png", frames / "c.png");
  CliRun r = Dockbench({"pose", "--camera", kCamera, "--layout",
                        kFixtures + "/layouts/ring8_distinguished.yaml", "--images",
                        frames.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  int invalid = 0, ok = 0;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    const auto j = ParsesAsJson(line);
    invalid += j["status"] == "invalid_image";
    ok += j["status"] == "ok";
  }
  EXPECT_EQ(invalid, 3);
  EXPECT_EQ(ok, 6);
  r = Dockbench({"layout", "fit", "--camera", kCamera, "--layout",
                 kFixtures + "/layouts/ring8_distinguished.yaml", "--images",
                 frames.string(), "-o", (dir / "fitted.yaml").string(), "--report",
                 (dir / "fit.md").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(Slurp(dir / "fit.md").find("invalid_image 3"), std::string::npos)
      << Slurp(dir / "fit.md").substr(0, 400);
  fs::create_directories(dir / "views");
  for (const char* v : {"left01.jpg", "left02.jpg", "left03.jpg", "left04.jpg"})
    fs::copy_file(kFixtures + "/calib/opencv-left/" + v, dir / "views" / v);
  fs::create_symlink("x.jpg", dir / "views" / "y.jpg");
  fs::create_symlink("y.jpg", dir / "views" / "x.jpg");
  // A calibration does not pass over a view it was given: one line naming it.
  r = Dockbench({"calib-air", "--target", kFixtures + "/calib/opencv-left/target.yaml",
                 "--images", (dir / "views").string(), "--quiet", "-o",
                 (dir / "cam.yaml").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("x.jpg: Too many levels of symbolic links"), std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "cam.yaml"));
}

// Errors that name what is wrong: the option, the frame, the user's camera.
TEST_F(BadInputTest, ErrorsNameTheOptionTheFrameAndTheUsersCamera) {
  const fs::path frames = dir / "frames";
  ASSERT_EQ(Dockbench({"render", "--camera", kCamera, "--layout", kLayout,
                       "--pose=0,0,0,0,0,5000", "-o", frames.string()})
                .code,
            0);
  // A camera of one row with --field odd names --field, not the camera's height.
  const std::string one_row =
      Edit(kCamera, "one-row.yaml", "image_height: 960", "image_height: 1");
  CliRun r = Dockbench({"pose", "--camera", one_row, "--layout", kLayout, "--images",
                        frames.string(), "--field", "odd"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--field odd: the camera's images have 1 row(s)"),
            std::string::npos)
      << r.err;
  // A camera file of other images: refused at the first frame, naming it.
  const std::string small =
      Edit(Edit(kCamera, "s1.yaml", "image_width: 1280", "image_width: 640"),
           "small.yaml", "image_height: 960", "image_height: 480");
  r = Dockbench({"pose", "--camera", small, "--layout", kLayout, "--images",
                 frames.string(), "-o", (dir / "p.jsonl").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("frame00000.png: the image is 1280 x 960 px, the camera file " +
                       small + " is for 640 x 480 px: give the camera of these images"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "p.jsonl"));
  // A later frame of another size: that frame's row names its file and the
  // user's camera, also with --field.
  const fs::path mixed = dir / "mixed";
  fs::create_directories(mixed);
  cv::Mat first;
  cv::resize(cv::imread((frames / "frame00000.png").string()), first, cv::Size(640, 480));
  cv::imwrite((mixed / "a.png").string(), first);
  fs::copy_file(frames / "frame00000.png", mixed / "b.png");
  for (const std::string field : {"frame", "even"}) {
    r = Dockbench({"pose", "--camera", small, "--layout", kLayout, "--images",
                   mixed.string(), "--field", field});
    ASSERT_EQ(r.code, 0) << r.err;
    std::istringstream lines(r.out);
    std::string line;
    std::getline(lines, line);
    std::getline(lines, line);
    const auto j = ParsesAsJson(line);
    EXPECT_EQ(j["status"], "invalid_image");
    EXPECT_NE(j["message"].get<std::string>().find(
                  "b.png: the image is 1280 x 960 px, the camera file's 640 x 480 px"),
              std::string::npos)
        << field << ": " << j["message"];
  }
  // layout fit over frames of another size says so, not only too_few_frames.
  r = Dockbench({"layout", "fit", "--camera", small, "--layout", kLayout, "--images",
                 frames.string(), "-o", (dir / "f.yaml").string()});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("the camera file's 640 x 480 px"), std::string::npos) << r.err;
  // --scale-distance beyond a tape measurement, both ways.
  for (const char* d : {"0,4,1e-300", "0,4,1e308"}) {
    r = Dockbench({"layout", "fit", "--camera", kCamera, "--layout", kLayout, "--images",
                   frames.string(), "-o", (dir / "f.yaml").string(), "--scale-distance",
                   d});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--scale-distance: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("must be in [1, 100000] mm"), std::string::npos) << r.err;
  }
  // --predict fits nothing: the fit's options are refused, not ignored.
  r = Dockbench({"calib-water", "--predict", "--air",
                 kFixtures + "/cameras/opencv_left_intrinsics.yml", "--port",
                 kFixtures + "/ports/acrylic_20mm_sea.yaml", "--estimate-index", "-o",
                 (dir / "w.yaml").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--predict excludes --estimate-index"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "f.yaml"));
  EXPECT_FALSE(fs::exists(dir / "w.yaml"));
}

// Loaders stay linear in their input: a frame of 200,000 pixel rows is read
// (a linear search per row was 2e10 comparisons), a repeated id in it is
// still found; a layout above the stated bound is refused at once, and one
// at the bound is checked for coinciding lights without comparing every pair.
TEST_F(BadInputTest, LoadersAreLinearAndLayoutsHaveABound) {
  std::string csv = "frame,id,u,v\n";
  for (int i = 0; i < 200000; ++i) csv += "f," + std::to_string(i) + ",1,2\n";
  std::string error;
  const auto frames = io::ParseObservationsCsv(csv, "big.csv", &error);
  ASSERT_TRUE(frames) << error;
  EXPECT_EQ(frames->at(0).landmark_ids.size(), 200000u);
  EXPECT_FALSE(io::ParseObservationsCsv(csv + "f,199999,3,4\n", "big.csv", &error));
  EXPECT_NE(error.find("landmark id 199999 given twice in frame 'f'"), std::string::npos)
      << error;
  auto grid_layout = [](int n, bool coincide) {
    std::ostringstream y;
    y << "landmarks:\n";
    for (int i = 0; i < n; ++i)
      y << "  - {id: " << i << ", position_mm: [" << (i % 40) * 50 << ", "
        << (i / 40) * 50 << ", " << (i % 7) << "]}\n";
    if (coincide) y << "  - {id: " << n << ", position_mm: [0, 0, 0]}\n";
    return y.str();
  };
  EXPECT_TRUE(io::ParseLayoutYaml(grid_layout(1000, false), "l.yaml", &error)) << error;
  EXPECT_FALSE(io::ParseLayoutYaml(grid_layout(999, true), "l.yaml", &error));
  EXPECT_NE(error.find("ids 0 and 999 coincide"), std::string::npos) << error;
  EXPECT_FALSE(io::ParseLayoutYaml(grid_layout(1001, false), "l.yaml", &error));
  EXPECT_NE(error.find("1001 landmarks, more than the 1000 a layout may have"),
            std::string::npos)
      << error;
  // Through the command line: above the bound, and a file too large to parse
  // in bounded memory (100,000 lights, 5 MB; yaml-cpp needs ~90x its text).
  for (const auto& [n, expected] : std::vector<std::pair<int, std::string>>{
           {1001, "more than the 1000 a layout may have"},
           {100000, "more than the 1 MiB this file may have"}}) {
    const std::string big = Write("big.yaml", grid_layout(n, false));
    const CliRun r = Dockbench({"layout", "check", "--layout", big, "--camera", kCamera,
                                "--envelope", kEnvelope, "-o", (dir / "out").string()});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  }
}

// A "billion laughs" file: nine levels of ten aliases name 10^9 nodes in
// 600 bytes, and every loader walks its tree. Refused from the parser's
// events before the walk, in any YAML input; a modest alias still works.
TEST_F(BadInputTest, YamlAliasBombsAreRefusedBeforeTheyExpand) {
  std::string bomb = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i <= 8; ++i) {
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) bomb += (k ? ", *a" : "*a") + std::to_string(i - 1);
    bomb += "]\n";
  }
  const std::string camera = Write("camera.yaml", bomb + "image_width: *a8\n");
  const std::string layout = Write("layout.yaml", bomb + "landmarks: *a8\n");
  const std::string envelope = Write("envelope.yaml", bomb + "distances_m: *a8\n");
  const std::string out = (dir / "out").string();
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"calib-compare", camera, kCamera},
           {"layout", "check", "--layout", layout, "--camera", kCamera, "--envelope",
            kEnvelope, "-o", out},
           {"layout", "check", "--layout", kLayout, "--camera", kCamera, "--envelope",
            envelope, "-o", out}}) {
    const CliRun r = Dockbench(args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("YAML aliases expand the document to more than"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // One anchor used a few times is a document like any other.
  const std::string aliased =
      Write("aliased.yaml",
            "landmarks:\n"
            "  - {id: 0, position_mm: [600, 0, 0], colour: &c blue}\n"
            "  - {id: 1, position_mm: [0, 600, 0], colour: *c}\n"
            "  - {id: 2, position_mm: [-600, 0, 0], colour: *c}\n"
            "  - {id: 3, position_mm: [0, -600, 10], colour: *c}\n");
  std::string error;
  const auto read = io::ReadLayoutFile(aliased, &error);
  ASSERT_TRUE(read) << error;
  EXPECT_EQ(read->landmarks[3].colour, "blue");
  EXPECT_FALSE(fs::exists(out));
}

// Values that got through and failed late or printed infinity: each is now
// refused where it is given, naming it.
TEST_F(BadInputTest, TrialsZeroATinySigmaAndATinySquareAreRefusedByName) {
  const std::string out = (dir / "out").string();
  const std::string tiny_square =
      Edit(kFixtures + "/calib/opencv-left/target.yaml", "target.yaml",
           "square_mm: [0-9.]+", "square_mm: 1e-300");
  for (const Case& c :
       std::vector<Case>{{{"groundtest", kStudy, "--trials", "0", "-o", out},
                          "--trials: must be in [1, 1e7]"},
                         {{"layout", "check", "--layout", kLayout, "--camera", kCamera,
                           "--envelope", kEnvelope, "--trials", "0", "-o", out},
                          "--trials: must be in [1, 1e7]"},
                         {{"pose", "--camera", kCamera, "--layout", kLayout, "--pixels",
                           kPixels, "--pixel-sigma", "1e-300", "-o", out},
                          "pixel_sigma_px: must be 0 (unknown) or in [1e-06, 1000] px"},
                         {{"calib-air", "--target", tiny_square, "--images",
                           kFixtures + "/calib/opencv-left", "--quiet", "-o", out},
                          "square_mm: must be in [0.01, 1e5] mm"}}) {
    const CliRun r = Dockbench(c.args);
    EXPECT_EQ(r.code, 2) << c.expected << ": " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos)
        << "'" << r.err << "' lacks '" << c.expected << "'";
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

// A layout or a study written in metres reads as a few millimetres: said in
// a note naming the file and the likely unit; the layout report's symmetry
// line says why every relabeling fits instead of ending empty.
TEST_F(BadInputTest, PositionsThatLookLikeMetresAreSaid) {
  const std::string metres = Write("metres.yaml",
                                   "name: in-metres\nlandmarks:\n"
                                   "  - {id: 0, position_mm: [0.6, 0, 0]}\n"
                                   "  - {id: 1, position_mm: [0, 0.6, 0]}\n"
                                   "  - {id: 2, position_mm: [-0.6, 0, 0]}\n"
                                   "  - {id: 3, position_mm: [0, -0.6, 0.1]}\n");
  const std::string envelope = Write(
      "env.yaml",
      "distances_m: [3]\nbearings_deg: [0]\nelevations_deg: [0]\ntrials_per_cell: 2\n"
      "seed: 1\n");
  CliRun r =
      Dockbench({"layout", "check", "--layout", metres, "--camera", kCamera, "--envelope",
                 envelope, "--quiet", "--no-plots", "-o", (dir / "check").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(
      r.err.find("dockbench: note: " + metres +
                 ": the lights lie within 1.7 mm of one another: positions are read in "
                 "millimetres "
                 "(a layout in metres?)"),
      std::string::npos)
      << r.err;
  EXPECT_NE(Slurp(dir / "check" / "report.md")
                .find("so any relabeling explains an image; positions are millimetres"),
            std::string::npos);
  // A study case 3.69 "mm" from the camera.
  std::string study = Slurp(kStudy);
  study = std::regex_replace(study, std::regex("\ncamera: \\.\\./"),
                             "\ncamera: " + kFixtures + "/");
  study = std::regex_replace(study, std::regex("\nlayout: \\.\\./"),
                             "\nlayout: " + kFixtures + "/");
  study = std::regex_replace(study, std::regex("position_mm: \\[99.2, -73.6, 3686.5\\]"),
                             "position_mm: [0.0992, -0.0736, 3.6865]");
  const std::string study_path = Write("study.yaml", study);
  r = Dockbench({"groundtest", study_path, "--trials", "2", "--no-plots", "--quiet", "-o",
                 (dir / "gt").string()});
  EXPECT_NE(r.err.find("case a: the station is 3.68"), std::string::npos) << r.err;
  // A study copied away from its relative camera: the error says why.
  const std::string copied = Write("copied.yaml", Slurp(kStudy));
  const CliRun lost = Dockbench({"groundtest", copied, "--trials", "2", "--quiet", "-o",
                                 (dir / "gt-copied").string()});
  EXPECT_EQ(lost.code, 2);
  EXPECT_NE(lost.err.find("is relative to the study file's folder"), std::string::npos)
      << lost.err;
  EXPECT_NE(r.err.find("mm from the camera: positions are read in millimetres (metres?)"),
            std::string::npos)
      << r.err;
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
