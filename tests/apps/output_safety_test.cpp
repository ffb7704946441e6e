// A user's files survive every output option of every subcommand: pointed at
// the user's folder, the current folder, a folder of theirs, a parent of the
// inputs, or an input itself, each output is refused with one line before
// anything is read or written; pointed at new places, a run adds its outputs
// and changes nothing else; a run that fails leaves nothing behind.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "../file_tree.h"
#include "cli_run.h"

namespace dockbench {
namespace {

namespace fs = std::filesystem;

// One output option of one subcommand. "{OUT}" in args is the output path;
// `inputs` are the files (in the user folder) the command reads.
struct OutputOption {
  std::string name;
  std::vector<std::string> args;
  bool folder;
  std::vector<std::string> inputs;
};

class OutputSafetyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("dockbench_output_safety_" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    user = dir / "user";
    fs::create_directories(user / "views");
    fs::create_directories(user / "theirs");
    std::ofstream(user / "keep.txt") << "the user's own notes\n";
    std::ofstream(user / "theirs" / "data.csv") << "1,2,3\n";
    fs::copy_file(kFixtures + "/cameras/synthetic_1280x960.yaml", user / "camera.yaml");
    fs::copy_file(kFixtures + "/layouts/paper_ring8.yaml", user / "layout.yaml");
    fs::copy_file(kFixtures + "/layouts/ring12.yaml", user / "layout2.yaml");
    fs::copy_file(kFixtures + "/pose/approach_pixels.csv", user / "pixels.csv");
    fs::copy_file(kFixtures + "/cameras/opencv_left_intrinsics.yml", user / "air.yaml");
    fs::copy_file(kFixtures + "/ports/acrylic_20mm_sea.yaml", user / "port.yaml");
    fs::copy_file(kFixtures + "/calib/opencv-left/target.yaml", user / "target.yaml");
    for (const char* v : {"left01.jpg", "left02.jpg", "left03.jpg", "left04.jpg"})
      fs::copy_file(kFixtures + "/calib/opencv-left/" + v, user / "views" / v);
    std::string study = Slurp(kFixtures + "/groundtest/paper_cases.yaml");
    study =
        std::regex_replace(study, std::regex("\ncamera: .*"), "\ncamera: camera.yaml");
    study =
        std::regex_replace(study, std::regex("\nlayout: .*"), "\nlayout: layout.yaml");
    std::ofstream(user / "study.yaml") << study;
    std::ofstream(user / "envelope.yaml")
        << "distances_m: [3, 6]\nbearings_deg: [0]\nelevations_deg: [0]\n"
           "trials_per_cell: 2\nseed: 1\n";
    const CliRun r =
        Dockbench({"render", "--camera", (user / "camera.yaml").string(), "--layout",
                   (user / "layout.yaml").string(), "--pose=0,0,0,0,0,5000", "-o",
                   (dir / "rendered").string()});
    ASSERT_EQ(r.code, 0) << r.err;
    fs::copy_file(dir / "rendered" / "frame00000.png", user / "frame.png");
    fs::remove_all(dir / "rendered");
    old_cwd = fs::current_path();
  }
  void TearDown() override {
    fs::current_path(old_cwd);
    fs::remove_all(dir);
  }
  std::string U(const std::string& name) const { return (user / name).string(); }

  std::vector<OutputOption> Options() const {
    const std::vector<std::string> cam_layout = {"--camera", U("camera.yaml"), "--layout",
                                                 U("layout.yaml")};
    auto with = [](std::vector<std::string> head, const std::vector<std::string>& tail) {
      head.insert(head.end(), tail.begin(), tail.end());
      return head;
    };
    const std::vector<std::string> calib_air = {"calib-air", "--target", U("target.yaml"),
                                                "--images",  U("views"), "--quiet",
                                                "--no-plots"};
    const std::vector<std::string> water_images = {
        "calib-water", "--target", U("target.yaml"),   "--images",
        U("views"),    "--model",  "pinhole",          "--quiet",
        "--no-plots",  "-o",       U("new-water.yaml")};
    const std::vector<std::string> predict = {"calib-water", "--predict", "--air",
                                              U("air.yaml"), "--port",    U("port.yaml"),
                                              "--no-plots"};
    const std::vector<std::string> air_ins = {"target.yaml", "views", "views/left01.jpg"};
    return {
        {"pose -o",
         with(with({"pose"}, cam_layout), {"--pixels", U("pixels.csv"), "-o", "{OUT}"}),
         false,
         {"camera.yaml", "layout.yaml", "pixels.csv"}},
        {"pose --annotate",
         with(with({"pose"}, cam_layout),
              {"--image", U("frame.png"), "-o", U("new.json"), "--annotate", "{OUT}"}),
         true,
         {"camera.yaml", "layout.yaml", "frame.png"}},
        {"simulate -o",
         with(with({"simulate"}, cam_layout), {"--pose=0,0,0,0,0,5000", "-o", "{OUT}"}),
         false,
         {"camera.yaml", "layout.yaml"}},
        {"groundtest -o",
         {"groundtest", U("study.yaml"), "--trials", "2", "--no-plots", "--quiet", "-o",
          "{OUT}"},
         true,
         {"study.yaml", "camera.yaml", "layout.yaml"}},
        {"layout check -o",
         {"layout", "check", "--layout", U("layout.yaml"), "--camera", U("camera.yaml"),
          "--envelope", U("envelope.yaml"), "--no-plots", "--quiet", "-o", "{OUT}"},
         true,
         {"layout.yaml", "camera.yaml", "envelope.yaml"}},
        {"layout compare -o",
         {"layout", "compare", "--layouts", U("layout.yaml"), U("layout2.yaml"),
          "--camera", U("camera.yaml"), "--envelope", U("envelope.yaml"), "--no-plots",
          "--quiet", "-o", "{OUT}"},
         true,
         {"layout2.yaml", "camera.yaml", "envelope.yaml"}},
        {"layout ring -o", {"layout", "ring", "--n", "8", "-o", "{OUT}"}, false, {}},
        {"calib-air -o", with(calib_air, {"-o", "{OUT}"}), false, air_ins},
        {"calib-air --report",
         with(calib_air, {"-o", U("new-air.yaml"), "--report", "{OUT}"}), true, air_ins},
        {"calib-air --json",
         with(calib_air, {"-o", U("new-air.yaml"), "--json", "{OUT}"}), false, air_ins},
        {"calib-air --cache",
         with(calib_air, {"-o", U("new-air.yaml"), "--cache", "{OUT}"}), false, air_ins},
        {"calib-water -o",
         with(predict, {"-o", "{OUT}"}),
         false,
         {"air.yaml", "port.yaml"}},
        {"calib-water --report",
         with(predict, {"-o", U("new-water.yaml"), "--report", "{OUT}"}),
         true,
         {"air.yaml", "port.yaml"}},
        {"calib-water --json",
         with(predict, {"-o", U("new-water.yaml"), "--json", "{OUT}"}),
         false,
         {"air.yaml", "port.yaml"}},
        {"calib-water --pinhole-output",
         with(water_images, {"--pinhole-output", "{OUT}"}), false, air_ins},
        {"calib-water --cache", with(water_images, {"--cache", "{OUT}"}), false, air_ins},
        {"render -o",
         with(with({"render"}, cam_layout), {"--pose=0,0,0,0,0,5000", "-o", "{OUT}"}),
         true,
         {"camera.yaml", "layout.yaml"}},
        {"robustness -o",
         with(with({"robustness"}, cam_layout),
              {"--trials", "1", "--ranges", "5", "-o", "{OUT}"}),
         false,
         {"camera.yaml", "layout.yaml"}},
    };
  }

  static std::vector<std::string> WithOut(std::vector<std::string> args,
                                          const std::string& out) {
    for (auto& a : args)
      if (a == "{OUT}") a = out;
    return args;
  }

  fs::path dir, user, old_cwd;
};

TEST_F(OutputSafetyTest, EveryOutputOptionRefusesToDestroyTheUsersFiles) {
  const auto before = Tree(dir);
  for (const OutputOption& o : Options()) {
    std::vector<std::string> targets = {user.string(), dir.string(), ".", ".."};
    for (const auto& in : o.inputs) targets.push_back(U(in));
    targets.push_back(U("keep.txt"));              // a file of the user's
    if (o.folder) targets.push_back(U("theirs"));  // a folder of the user's, not empty
    for (const auto& target : targets) {
      fs::current_path(user);  // "." is the user's folder, ".." holds it
      const CliRun r = Dockbench(WithOut(o.args, target));
      fs::current_path(old_cwd);
      EXPECT_EQ(r.code, 2) << o.name << " " << target << ": " << r.err;
      EXPECT_EQ(r.err.rfind("dockbench: ", 0), 0u)
          << o.name << " " << target << ": " << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1)
          << o.name << " " << target << ": " << r.err;
      EXPECT_EQ(Tree(dir), before)
          << o.name << " " << target << " changed the user's files: " << r.err;
    }
  }
}

TEST_F(OutputSafetyTest, ARunAddsItsOutputsAndChangesNothingElse) {
  const auto before = Tree(dir);
  for (const OutputOption& o : Options()) {
    const fs::path out = dir / "fresh" / "out";
    fs::create_directories(out.parent_path());
    const CliRun r = Dockbench(WithOut(o.args, out.string()));
    ASSERT_EQ(r.code, 0) << o.name << ": " << r.err;
    EXPECT_TRUE(o.folder ? fs::is_directory(out) : fs::is_regular_file(out)) << o.name;
    if (o.folder) {
      EXPECT_TRUE(fs::exists(out / ".dockbench-output")) << o.name;
    }
    // Again onto its own output: replaced (robustness renders every
    // deformation level: once is enough for its single file output).
    if (o.name != "robustness -o") {
      const CliRun again = Dockbench(WithOut(o.args, out.string()));
      EXPECT_EQ(again.code, 0) << o.name << ": " << again.err;
    }
    if (o.folder) {
      // Not once the user has put a file of theirs into it.
      std::ofstream(out / "mine.txt") << "mine";
      const CliRun refused = Dockbench(WithOut(o.args, out.string()));
      EXPECT_EQ(refused.code, 2) << o.name;
      EXPECT_NE(refused.err.find("mine.txt"), std::string::npos) << refused.err;
      EXPECT_EQ(Slurp(out / "mine.txt"), "mine");
    }
    fs::remove_all(dir / "fresh");
    // Only the other new files the command was told to write appear in the user's folder.
    auto after = Tree(dir);
    for (const char* extra :
         {"user/new.json", "user/new-air.yaml", "user/new-water.yaml"})
      after.erase(extra);
    EXPECT_EQ(after, before) << o.name;
    for (const char* extra : {"new.json", "new-air.yaml", "new-water.yaml"})
      fs::remove(user / extra);
  }
}

TEST_F(OutputSafetyTest, SeveralOutputsAreWrittenAllOrNone) {
  const auto before = Tree(dir);
  // The third output's folder does not exist: refused before anything is
  // read, and the first two are not written.
  CliRun r = Dockbench({"calib-air", "--target", U("target.yaml"), "--images", U("views"),
                        "--quiet", "-o", U("cam.yaml"), "--report", U("report"), "--json",
                        U("no/such/folder/r.json")});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--json"), std::string::npos) << r.err;
  EXPECT_EQ(Tree(dir), before);
  // A run that fails after reading (too few views with the target) writes none of them.
  fs::create_directories(dir / "few");
  fs::copy_file(user / "views" / "left01.jpg", dir / "few" / "left01.jpg");
  r = Dockbench({"calib-air", "--target", U("target.yaml"), "--images",
                 (dir / "few").string(), "--quiet", "-o", U("cam.yaml"), "--report",
                 U("report"), "--json", U("r.json"), "--cache", U("cache.json")});
  EXPECT_EQ(r.code, 2) << r.err;
  fs::remove_all(dir / "few");
  EXPECT_EQ(Tree(dir), before);
  // --annotate on an unreadable frame: no folder is left.
  std::ofstream(dir / "broken.png") << "not a png";
  r = Dockbench({"pose", "--camera", U("camera.yaml"), "--layout", U("layout.yaml"),
                 "--image", (dir / "broken.png").string(), "--annotate", U("annotated")});
  EXPECT_EQ(r.code, 2);
  fs::remove(dir / "broken.png");
  EXPECT_EQ(Tree(dir), before);
}

TEST_F(OutputSafetyTest, ACacheThatIsNotACacheIsNotOverwritten) {
  // A file of the user's: kept, as every file output keeps one; and with
  // --overwrite still, since it is not a detection cache.
  for (bool overwrite : {false, true}) {
    std::vector<std::string> args = {
        "calib-air", "--target", U("target.yaml"), "--images", U("views"),
        "--quiet",   "-o",       U("cam.yaml"),    "--cache",  U("keep.txt")};
    if (overwrite) args.push_back("--overwrite");
    const CliRun r = Dockbench(args);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(
        r.err.find(overwrite ? "not a detection cache" : "not written by dockbench"),
        std::string::npos)
        << r.err;
    EXPECT_EQ(Slurp(user / "keep.txt"), "the user's own notes\n");
    EXPECT_FALSE(fs::exists(user / "cam.yaml"));
  }
}

// A file output onto a file the user has (a ROS calibration of another
// tool, notes) is refused with one line and the file kept; with --overwrite
// it is replaced; a file dockbench wrote is replaced without (the re-run of
// ARunAddsItsOutputsAndChangesNothingElse).
TEST_F(OutputSafetyTest, AFileTheUserHasIsReplacedOnlyWithOverwrite) {
  for (const OutputOption& o : Options()) {
    if (o.folder || o.name == "calib-air --cache" || o.name == "calib-water --cache")
      continue;  // a cache is replaced only by a cache (the test above)
    std::ofstream(user / "theirs.yaml") << "the user's own file\n";
    const auto before = Tree(dir);
    const CliRun kept = Dockbench(WithOut(o.args, U("theirs.yaml")));
    EXPECT_EQ(kept.code, 2) << o.name << ": " << kept.err;
    EXPECT_NE(kept.err.find("exists and was not written by dockbench: not replaced "
                            "(--overwrite replaces it)"),
              std::string::npos)
        << o.name << ": " << kept.err;
    EXPECT_EQ(Tree(dir), before) << o.name;
    std::vector<std::string> args = WithOut(o.args, U("theirs.yaml"));
    args.push_back("--overwrite");
    const CliRun replaced = Dockbench(args);
    EXPECT_EQ(replaced.code, 0) << o.name << ": " << replaced.err;
    EXPECT_NE(Slurp(user / "theirs.yaml"), "the user's own file\n") << o.name;
    fs::remove(user / "theirs.yaml");
    for (const char* extra : {"new.json", "new-air.yaml", "new-water.yaml"})
      fs::remove(user / extra);
  }
}

// Every file output through a link to a file not yet made: the target is
// written with the umask's mode and the link stays; through a loop, every
// output (file or folder) is refused with one line and nothing changes.
TEST_F(OutputSafetyTest, LinksAreFollowedNeverReplacedAndALoopIsRefused) {
  const mode_t old_mask = ::umask(022);
  fs::create_symlink("loop-b", user / "loop-a");
  fs::create_symlink("loop-a", user / "loop-b");
  for (const OutputOption& o : Options()) {
    const auto before = Tree(dir);
    const CliRun loop = Dockbench(WithOut(o.args, U("loop-a")));
    EXPECT_EQ(loop.code, 2) << o.name << ": " << loop.err;
    EXPECT_NE(loop.err.find("link loop"), std::string::npos)
        << o.name << ": " << loop.err;
    EXPECT_EQ(std::count(loop.err.begin(), loop.err.end(), '\n'), 1) << loop.err;
    EXPECT_EQ(Tree(dir), before) << o.name;
    if (o.folder) continue;
    fs::create_symlink("made-by-link", user / "link");
    const CliRun r = Dockbench(WithOut(o.args, U("link")));
    EXPECT_EQ(r.code, 0) << o.name << ": " << r.err;
    EXPECT_TRUE(fs::is_symlink(user / "link")) << o.name;
    EXPECT_TRUE(fs::is_regular_file(user / "made-by-link")) << o.name;
    EXPECT_EQ(fs::status(user / "made-by-link").permissions(),
              fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                  fs::perms::others_read)
        << o.name;
    fs::remove(user / "link");
    fs::remove(user / "made-by-link");
    for (const char* extra : {"new.json", "new-air.yaml", "new-water.yaml"})
      fs::remove(user / extra);
  }
  ::umask(old_mask);
}

// Two outputs may not share the standard output; each pair is refused by
// name before anything is read.
TEST_F(OutputSafetyTest, AtMostOneOutputIsTheStandardOutput) {
  const auto before = Tree(dir);
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"layout", "fit", "--camera", U("camera.yaml"), "--layout", U("layout.yaml"),
        "--images", U("views"), "-o", "-"},
       "--report -: the standard output already carries -o"},
      {{"calib-air", "--target", U("target.yaml"), "--images", U("views"), "--quiet",
        "-o", "-", "--json", "-"},
       "at most one output may be '-'"},
      {{"calib-water", "--predict", "--air", U("air.yaml"), "--port", U("port.yaml"),
        "-o", "-", "--json", "-"},
       "at most one output may be '-'"},
  };
  for (const auto& [args, expected] : cases) {
    const CliRun r = Dockbench(args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out.substr(0, 200);
  }
  EXPECT_EQ(Tree(dir), before);
}

CliRun DockbenchInto(std::ostream& out, std::vector<std::string> args) {
  args.insert(args.begin(), "dockbench");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream err;
  const int code = RunDockbench(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, "", err.str()};
}

// A write that fails after the run (a full disk, a device, a full standard
// output) is exit 1 with one line, and every file output is as it was.
TEST_F(OutputSafetyTest, AFailedStreamOrDeviceLeavesEveryOtherOutputAsItWas) {
  std::ofstream(user / "cam.yaml") << "the user's camera\n";
  const auto before = Tree(dir);
  const std::vector<std::string> air = {"calib-air", "--target", U("target.yaml"),
                                        "--images",  U("views"), "--quiet"};
  auto with = [](std::vector<std::string> head, const std::vector<std::string>& tail) {
    head.insert(head.end(), tail.begin(), tail.end());
    return head;
  };
  CliRun r =
      Dockbench(with(air, {"-o", U("cam.yaml"), "--overwrite", "--json", "/dev/full"}));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("--json /dev/full: write failed"), std::string::npos) << r.err;
  EXPECT_EQ(Tree(dir), before);
  FullStream full;
  r = DockbenchInto(full, with(air, {"-o", U("cam.yaml"), "--overwrite", "--json", "-",
                                     "--report", U("report"), "--no-plots"}));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("the standard output"), std::string::npos) << r.err;
  EXPECT_EQ(Tree(dir), before);
  r = Dockbench({"pose", "--camera", U("camera.yaml"), "--layout", U("layout.yaml"),
                 "--image", U("frame.png"), "-o", "/dev/full", "--report", U("rep"),
                 "--annotate", U("annotated")});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(Tree(dir), before);
  // A full standard output after a successful run is a failure too.
  r = DockbenchInto(full, {"pose", "--camera", U("camera.yaml"), "--layout",
                           U("layout.yaml"), "--pixels", U("pixels.csv")});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace
}  // namespace dockbench
