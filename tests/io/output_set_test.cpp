// OutputSet: what a command may write, and that a failure changes nothing.
#include "dockbench/io/output_set.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../file_tree.h"
#include "dockbench/io/file_util.h"

namespace dockbench::io {
namespace {

namespace fs = std::filesystem;

class OutputSetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("dockbench_outputs_" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    old_cwd = fs::current_path();
  }
  void TearDown() override {
    fs::current_path(old_cwd);
    fs::remove_all(dir);
  }
  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }
  // A file as a previous dockbench run left it (carrying its mark).
  fs::path WriteAsDockbench(const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    std::string error;
    EXPECT_TRUE(WriteFileAtomically(p.string(), text, &error)) << error;
    return p;
  }
  fs::path dir, old_cwd;
};

TEST_F(OutputSetTest, WritesFilesAndFoldersAndMarksTheFolders) {
  OutputSet s;
  s.AddFile((dir / "a.yaml").string(), "-o");
  s.AddFolder((dir / "report").string(), "--report");
  std::string error;
  ASSERT_TRUE(s.Check(&error)) << error;
  ASSERT_TRUE(s.StageFile((dir / "a.yaml").string(), "camera\n", &error)) << error;
  const auto staging = s.StagingFolder((dir / "report").string(), &error);
  ASSERT_TRUE(staging) << error;
  std::ofstream(fs::path(*staging) / "report.md") << "# report\n";
  fs::create_directories(fs::path(*staging) / "plots");
  std::ofstream(fs::path(*staging) / "plots" / "a.png") << "png";
  // Nothing at the destinations before the commit.
  EXPECT_FALSE(fs::exists(dir / "a.yaml"));
  EXPECT_FALSE(fs::exists(dir / "report"));
  ASSERT_TRUE(s.Commit("test", &error)) << error;
  EXPECT_EQ(Slurp(dir / "a.yaml"), "camera\n");
  EXPECT_EQ(Slurp(dir / "report" / "report.md"), "# report\n");
  const std::string manifest = Slurp(dir / "report" / OutputSet::ManifestName());
  EXPECT_NE(manifest.find("report.md\n"), std::string::npos);
  EXPECT_NE(manifest.find("plots/a.png\n"), std::string::npos);
  // Nothing staged is left beside them.
  EXPECT_EQ(Tree(dir).size(),
            6u);  // a.yaml, report/, its manifest, report.md, plots/, plots/a.png
}

TEST_F(OutputSetTest, ReplacesOnlyAFolderItWroteItself) {
  const std::string report = (dir / "report").string();
  auto write_report = [&](const std::string& text, std::string* error) {
    return WriteDirectoryAtomically(
        report,
        [&](const std::string& staging, std::string*) {
          std::ofstream(fs::path(staging) / "report.md") << text;
          return true;
        },
        error);
  };
  std::string error;
  ASSERT_TRUE(write_report("one", &error)) << error;
  ASSERT_TRUE(write_report("two", &error)) << error;  // its own: replaced
  EXPECT_EQ(Slurp(dir / "report" / "report.md"), "two");
  // A file the user put there: never replaced.
  Write("report/notes.txt", "mine");
  EXPECT_FALSE(write_report("three", &error));
  EXPECT_NE(error.find("notes.txt"), std::string::npos) << error;
  EXPECT_EQ(Slurp(dir / "report" / "notes.txt"), "mine");
  EXPECT_EQ(Slurp(dir / "report" / "report.md"), "two");
  // A non-empty folder without the manifest: never replaced.
  Write("theirs/data.csv", "1,2");
  EXPECT_FALSE(WriteDirectoryAtomically(
      (dir / "theirs").string(), [](const std::string&, std::string*) { return true; },
      &error));
  EXPECT_NE(error.find("not written by dockbench"), std::string::npos) << error;
  EXPECT_EQ(Slurp(dir / "theirs" / "data.csv"), "1,2");
  // An empty folder is used.
  fs::create_directories(dir / "empty");
  EXPECT_TRUE(WriteDirectoryAtomically((dir / "empty").string(),
                                       [](const std::string& staging, std::string*) {
                                         std::ofstream(fs::path(staging) / "x") << "x";
                                         return true;
                                       },
                                       &error))
      << error;
  EXPECT_EQ(Slurp(dir / "empty" / "x"), "x");
}

TEST_F(OutputSetTest, RefusesTheCurrentFolderItsParentsAndFoldersHoldingInputs) {
  Write("inputs/camera.yaml", "camera");
  fs::create_directories(dir / "work");
  fs::current_path(dir / "work");
  std::string error;
  for (const std::string& out :
       {std::string("."), (dir / "work").string(), dir.string(), std::string("..")}) {
    OutputSet s;
    s.AddFolder(out, "-o");
    EXPECT_FALSE(s.Check(&error)) << out;
    EXPECT_NE(error.find("current folder"), std::string::npos) << error;
  }
  for (const fs::path& out : {dir / "inputs", dir / "inputs" / "."}) {
    OutputSet s;
    s.AddInput((dir / "inputs" / "camera.yaml").string());
    s.AddFolder(out.string(), "--report");
    EXPECT_FALSE(s.Check(&error)) << out;
    EXPECT_NE(error.find("holds the input"), std::string::npos) << error;
  }
  // The same file by another name: a link, a path with "..".
  fs::create_symlink(dir / "inputs" / "camera.yaml", dir / "link.yaml");
  for (const fs::path& out : {dir / "inputs" / "camera.yaml", dir / "link.yaml",
                              dir / "work" / ".." / "inputs" / "camera.yaml"}) {
    OutputSet s;
    s.AddInput((dir / "inputs" / "camera.yaml").string());
    s.AddFile(out.string(), "-o");
    EXPECT_FALSE(s.Check(&error)) << out;
    EXPECT_NE(error.find("is also an input"), std::string::npos) << error;
  }
  fs::create_hard_link(dir / "inputs" / "camera.yaml", dir / "hard.yaml");
  OutputSet hard;
  hard.AddInput((dir / "inputs" / "camera.yaml").string());
  hard.AddFile((dir / "hard.yaml").string(), "-o");
  EXPECT_FALSE(hard.Check(&error));
  EXPECT_EQ(Slurp(dir / "inputs" / "camera.yaml"), "camera");
}

TEST_F(OutputSetTest, RefusesClashingOutputsAndMissingFolders) {
  std::string error;
  OutputSet same;
  same.AddFile((dir / "a.json").string(), "-o");
  same.AddFile((dir / "a.json").string(), "--json");
  EXPECT_FALSE(same.Check(&error));
  EXPECT_NE(error.find("also the output of -o"), std::string::npos) << error;
  OutputSet inside;
  inside.AddFolder((dir / "report").string(), "--report");
  inside.AddFile((dir / "report" / "camera.yaml").string(), "-o");
  EXPECT_FALSE(inside.Check(&error));
  EXPECT_NE(error.find("inside the folder of --report"), std::string::npos) << error;
  OutputSet missing;
  missing.AddFile((dir / "no" / "such" / "a.yaml").string(), "-o");
  EXPECT_FALSE(missing.Check(&error));
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
  OutputSet folder_as_file;
  folder_as_file.AddFile(dir.string(), "-o");
  EXPECT_FALSE(folder_as_file.Check(&error));
  Write("file", "x");
  OutputSet file_as_folder;
  file_as_folder.AddFolder((dir / "file").string(), "-o");
  EXPECT_FALSE(file_as_folder.Check(&error));
  EXPECT_NE(error.find("not a folder"), std::string::npos) << error;
  EXPECT_EQ(Slurp(dir / "file"), "x");
}

TEST_F(OutputSetTest, AFailedCommitOrAnExceptionChangesNothing) {
  WriteAsDockbench("old.yaml", "old");
  const auto before = Tree(dir);
  std::string error;
  {
    OutputSet s;
    s.AddFile((dir / "old.yaml").string(), "-o");
    s.AddFile((dir / "later.json").string(), "--json");
    s.AddFolder((dir / "report").string(), "--report");
    ASSERT_TRUE(s.Check(&error)) << error;
    ASSERT_TRUE(s.StageFile((dir / "old.yaml").string(), "new", &error));
    ASSERT_TRUE(s.StageFile((dir / "later.json").string(), "{}", &error));
    ASSERT_TRUE(s.StagingFolder((dir / "report").string(), &error));
    // Between the check and the commit, someone puts a file of theirs into
    // the way of the third output: the commit refuses and restores all.
    Write("report/theirs.txt", "theirs");
    EXPECT_FALSE(s.Commit("test", &error));
  }
  auto after = Tree(dir);
  after.erase("report");
  after.erase("report/theirs.txt");
  EXPECT_EQ(after, before);
  fs::remove_all(dir / "report");
  try {
    OutputSet s;
    s.AddFolder((dir / "frames").string(), "-o");
    ASSERT_TRUE(s.Check(&error));
    const auto staging = s.StagingFolder((dir / "frames").string(), &error);
    std::ofstream(fs::path(*staging) / "frame0.png") << "png";
    throw std::runtime_error("render failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(Tree(dir), before);  // no .partial folder left
}

TEST_F(OutputSetTest, ALongValidNameStaysValidAndLinksAndDevicesAreWrittenThrough) {
  const std::string name(250, 'a');
  std::string error;
  ASSERT_TRUE(WriteFileAtomically((dir / name).string(), "x", &error)) << error;
  EXPECT_EQ(Slurp(dir / name), "x");
  // A link is followed: its target is replaced, the link kept.
  WriteAsDockbench("target.yaml", "old");
  fs::create_symlink(dir / "target.yaml", dir / "link.yaml");
  ASSERT_TRUE(WriteFileAtomically((dir / "link.yaml").string(), "new", &error)) << error;
  EXPECT_TRUE(fs::is_symlink(dir / "link.yaml"));
  EXPECT_EQ(Slurp(dir / "target.yaml"), "new");
  // A device is written into, not replaced by a file.
  ASSERT_TRUE(WriteFileAtomically("/dev/null", "x", &error)) << error;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST_F(OutputSetTest, MissingParentsOfAFolderAreMadeAndRemovedOnFailure) {
  std::string error;
  {
    OutputSet s;
    s.AddFolder((dir / "a" / "b" / "report").string(), "-o");
    ASSERT_TRUE(s.Check(&error)) << error;
    ASSERT_TRUE(s.StagingFolder((dir / "a" / "b" / "report").string(), &error)) << error;
  }
  EXPECT_FALSE(fs::exists(dir / "a"));
  EXPECT_TRUE(WriteDirectoryAtomically(
      (dir / "a" / "b" / "report").string(),
      [](const std::string&, std::string*) { return true; }, &error));
  EXPECT_TRUE(fs::is_directory(dir / "a" / "b" / "report"));
}

// An existing file is replaced only when dockbench wrote it (its mark) or
// overwriting is allowed; a copy of dockbench's file, or a file the user
// made, is the user's.
TEST_F(OutputSetTest, AFileDockbenchDidNotWriteIsKeptUnlessOverwriteIsAllowed) {
  Write("mine.yaml", "the user's calibration");
  const auto before = Tree(dir);
  std::string error;
  EXPECT_FALSE(WriteFileAtomically((dir / "mine.yaml").string(), "new", &error));
  EXPECT_EQ(error, (dir / "mine.yaml").string() +
                       ": exists and was not written by dockbench: not replaced "
                       "(--overwrite replaces it)");
  EXPECT_FALSE(WriteFileAtomically((dir / "mine.yaml").string(), "new", &error, false,
                                   "overwrite=True"));
  EXPECT_NE(error.find("(overwrite=True replaces it)"), std::string::npos) << error;
  EXPECT_EQ(Tree(dir), before);
  // Allowed: replaced, and marked as dockbench's from then on.
  ASSERT_TRUE(WriteFileAtomically((dir / "mine.yaml").string(), "new", &error, true))
      << error;
  EXPECT_EQ(Slurp(dir / "mine.yaml"), "new");
  EXPECT_TRUE(OutputSet::WrittenByDockbench((dir / "mine.yaml").string()));
  ASSERT_TRUE(WriteFileAtomically((dir / "mine.yaml").string(), "newer", &error))
      << error;
  EXPECT_EQ(Slurp(dir / "mine.yaml"), "newer");
  // A copy (cp keeps no attributes) is the user's again.
  fs::copy_file(dir / "mine.yaml", dir / "copy.yaml");
  EXPECT_FALSE(OutputSet::WrittenByDockbench((dir / "copy.yaml").string()));
  EXPECT_FALSE(WriteFileAtomically((dir / "copy.yaml").string(), "x", &error));
  // Through a link to the user's file: the same rule for its target.
  fs::create_symlink("copy.yaml", dir / "link.yaml");
  EXPECT_FALSE(WriteFileAtomically((dir / "link.yaml").string(), "x", &error));
  EXPECT_EQ(Slurp(dir / "copy.yaml"), "newer");
  // Devices are written into whatever the rule: they hold no file of the user's.
  EXPECT_TRUE(WriteFileAtomically("/dev/null", "x", &error)) << error;
}

mode_t Mode(const fs::path& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 ? st.st_mode & 07777 : 0;
}

TEST_F(OutputSetTest, ADanglingLinkGetsItsTargetAndALoopIsRefused) {
  std::string error;
  // The link to a file not yet made: the target is created, the link kept.
  fs::create_symlink("new.csv", dir / "link.csv");
  ASSERT_TRUE(WriteFileAtomically((dir / "link.csv").string(), "a\n", &error)) << error;
  EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
  EXPECT_EQ(fs::read_symlink(dir / "link.csv"), "new.csv");
  EXPECT_EQ(Slurp(dir / "new.csv"), "a\n");
  // Through a chain of two links, one of them relative to another folder.
  fs::create_directories(dir / "sub");
  fs::create_symlink("../sub/target.csv", dir / "sub" / "hop");
  fs::create_symlink(dir / "sub" / "hop", dir / "first");
  ASSERT_TRUE(WriteFileAtomically((dir / "first").string(), "b\n", &error)) << error;
  EXPECT_EQ(Slurp(dir / "sub" / "target.csv"), "b\n");
  EXPECT_TRUE(fs::is_symlink(dir / "first") && fs::is_symlink(dir / "sub" / "hop"));
  // A folder output through a dangling link: made at the link's target.
  fs::create_symlink("report-target", dir / "report-link");
  ASSERT_TRUE(WriteDirectoryAtomically((dir / "report-link").string(),
                                       [](const std::string& d, std::string*) {
                                         std::ofstream(fs::path(d) / "r.md") << "r";
                                         return true;
                                       },
                                       &error))
      << error;
  EXPECT_TRUE(fs::is_symlink(dir / "report-link"));
  EXPECT_EQ(Slurp(dir / "report-target" / "r.md"), "r");
  // A loop, for a file and a folder: refused by name, nothing written.
  fs::create_symlink("loop-b", dir / "loop-a");
  fs::create_symlink("loop-a", dir / "loop-b");
  const auto before = Tree(dir);
  for (bool folder : {false, true}) {
    OutputSet s;
    if (folder)
      s.AddFolder((dir / "loop-a").string(), "--report");
    else
      s.AddFile((dir / "loop-a").string(), "-o");
    EXPECT_FALSE(s.Check(&error));
    EXPECT_NE(error.find("link loop"), std::string::npos) << error;
    EXPECT_EQ(error.rfind(folder ? "--report " : "-o ", 0), 0u) << error;
  }
  EXPECT_EQ(Tree(dir), before);
}

TEST_F(OutputSetTest, NoFileIsMadeSetuidOrWiderThanTheUmask) {
  const mode_t old_mask = ::umask(027);
  std::string error;
  // A new file, directly and through a dangling link: 0666 less the umask.
  fs::create_symlink("via-link.csv", dir / "link.csv");
  for (const char* name : {"new.csv", "link.csv"})
    ASSERT_TRUE(WriteFileAtomically((dir / name).string(), "x", &error)) << error;
  EXPECT_EQ(Mode(dir / "new.csv"), 0640u);
  EXPECT_EQ(Mode(dir / "via-link.csv"), 0640u);
  // A replaced file keeps its bits less the umask's, never the special ones.
  const fs::path old = WriteAsDockbench("old.csv", "old");
  ASSERT_EQ(::chmod(old.c_str(), 07777), 0);
  ASSERT_TRUE(WriteFileAtomically(old.string(), "new", &error)) << error;
  EXPECT_EQ(Slurp(old), "new");
  EXPECT_EQ(Mode(old), 0750u);
  ASSERT_EQ(::chmod(old.c_str(), 0600), 0);
  ASSERT_TRUE(WriteFileAtomically(old.string(), "newer", &error)) << error;
  EXPECT_EQ(Mode(old), 0600u);
  // A folder output and what is written into it.
  ASSERT_TRUE(WriteDirectoryAtomically((dir / "report").string(),
                                       [](const std::string& d, std::string*) {
                                         std::ofstream(fs::path(d) / "r.md") << "r";
                                         return true;
                                       },
                                       &error))
      << error;
  EXPECT_EQ(Mode(dir / "report") & 07000, 0u);
  EXPECT_EQ(Mode(dir / "report") & 0027, 0u);
  EXPECT_EQ(Mode(dir / "report" / "r.md"), 0640u);
  ::umask(old_mask);
}

TEST_F(OutputSetTest, AtMostOneOutputIsTheStandardOutput) {
  OutputSet s;
  s.AddFile("-", "-o");
  s.AddFile("-", "--json");
  std::string error;
  EXPECT_FALSE(s.Check(&error));
  EXPECT_EQ(error,
            "--json -: the standard output already carries -o: at most one output may be "
            "'-'; give --json a file");
  // One is written, into the stream Commit is given.
  OutputSet one;
  one.AddFile("-", "-o");
  ASSERT_TRUE(one.Check(&error)) << error;
  ASSERT_TRUE(one.StageFile("-", "text\n", &error)) << error;
  std::ostringstream out;
  ASSERT_TRUE(one.Commit("test", &error, &out)) << error;
  EXPECT_EQ(out.str(), "text\n");
}

TEST_F(OutputSetTest, AStreamOrDeviceThatFailsLeavesEveryFileAsItWas) {
  WriteAsDockbench("cam.yaml", "old camera");
  const auto before = Tree(dir);
  std::string error;
  {
    // The standard output fails: the file and the folder are not committed.
    OutputSet s;
    s.AddFile((dir / "cam.yaml").string(), "-o");
    s.AddFolder((dir / "report").string(), "--report");
    s.AddFile("-", "--json");
    ASSERT_TRUE(s.Check(&error)) << error;
    ASSERT_TRUE(s.StageFile((dir / "cam.yaml").string(), "new camera", &error));
    const auto staging = s.StagingFolder((dir / "report").string(), &error);
    ASSERT_TRUE(staging) << error;
    std::ofstream(fs::path(*staging) / "report.md") << "# r\n";
    ASSERT_TRUE(s.StageFile("-", "{}", &error));
    FullStream full;
    EXPECT_FALSE(s.Commit("test", &error, &full));
    EXPECT_TRUE(s.write_failed());
    EXPECT_NE(error.find("--json - (the standard output): write failed"),
              std::string::npos)
        << error;
  }
  EXPECT_EQ(Tree(dir), before);
  {
    // A device that fails (/dev/full): the same.
    OutputSet s;
    s.AddFile((dir / "cam.yaml").string(), "-o");
    s.AddFile("/dev/full", "--json");
    ASSERT_TRUE(s.Check(&error)) << error;
    ASSERT_TRUE(s.StageFile((dir / "cam.yaml").string(), "new camera", &error));
    ASSERT_TRUE(s.StageFile("/dev/full", "{}", &error));
    EXPECT_FALSE(s.Commit("test", &error));
    EXPECT_TRUE(s.write_failed());
    EXPECT_NE(error.find("--json /dev/full: write failed"), std::string::npos) << error;
  }
  EXPECT_EQ(Tree(dir), before);
}

// An output written as the run goes (a pose log too long for memory): a
// file's beside it, the standard output's in a spool file of the temporary
// folder that neither a commit nor a failure leaves behind.
TEST_F(OutputSetTest, AStagingFileIsWrittenAsTheRunGoesAndItsSpoolNeverStays) {
  const fs::path tmp = dir / "tmp";
  fs::create_directories(tmp);
  const char* old_tmpdir = std::getenv("TMPDIR");
  const std::string saved = old_tmpdir ? old_tmpdir : "";
  ::setenv("TMPDIR", tmp.c_str(), 1);
  std::string error;
  {
    OutputSet s;
    s.AddFile((dir / "poses.jsonl").string(), "-o");
    s.AddFile("-", "--json");
    ASSERT_TRUE(s.Check(&error)) << error;
    const auto file = s.StagingFile((dir / "poses.jsonl").string(), &error);
    ASSERT_TRUE(file) << error;
    EXPECT_EQ(fs::path(*file).parent_path(), dir);
    std::ofstream(*file) << "a\n";
    const auto spool = s.StagingFile("-", &error);
    ASSERT_TRUE(spool) << error;
    EXPECT_EQ(fs::path(*spool).parent_path(), tmp);
    std::ofstream(*spool) << "b\n";
    EXPECT_FALSE(fs::exists(dir / "poses.jsonl"));  // nothing until the commit
    std::ostringstream out;
    ASSERT_TRUE(s.Commit("test", &error, &out)) << error;
    EXPECT_EQ(out.str(), "b\n");
    std::ifstream in(dir / "poses.jsonl");
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "a\n");
    EXPECT_TRUE(fs::is_empty(tmp));
  }
  {
    // Not committed (an error in the run): the spool goes, the stream
    // gets nothing.
    OutputSet s;
    s.AddFile("-", "-o");
    ASSERT_TRUE(s.Check(&error)) << error;
    const auto spool = s.StagingFile("-", &error);
    ASSERT_TRUE(spool) << error;
    std::ofstream(*spool) << "partial\n";
    EXPECT_FALSE(fs::is_empty(tmp));
  }
  EXPECT_TRUE(fs::is_empty(tmp));
  {
    // A failing stream: the spool goes too.
    OutputSet s;
    s.AddFile("-", "-o");
    ASSERT_TRUE(s.Check(&error)) << error;
    const auto spool = s.StagingFile("-", &error);
    ASSERT_TRUE(spool) << error;
    std::ofstream(*spool) << "x\n";
    FullStream full;
    EXPECT_FALSE(s.Commit("test", &error, &full));
    EXPECT_TRUE(s.write_failed());
  }
  EXPECT_TRUE(fs::is_empty(tmp));
  if (old_tmpdir)
    ::setenv("TMPDIR", saved.c_str(), 1);
  else
    ::unsetenv("TMPDIR");
}

TEST(ReadTextFile, RefusesDevicesPipesAndFilesAboveTheCap) {
  std::string error;
  EXPECT_FALSE(ReadTextFile("/dev/zero", &error));
  EXPECT_NE(error.find("not a regular file"), std::string::npos) << error;
  const fs::path fifo =
      fs::temp_directory_path() / ("dockbench_fifo_" + std::to_string(::getpid()));
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_FALSE(ReadTextFile(fifo.string(), &error));  // and does not wait for a writer
  fs::remove(fifo);
  const fs::path big =
      fs::temp_directory_path() / ("dockbench_big_" + std::to_string(::getpid()));
  {
    std::ofstream out(big);
    out.seekp(static_cast<std::streamoff>(kMaxInputFileBytes));
    out << "x";
  }
  EXPECT_FALSE(ReadTextFile(big.string(), &error));
  EXPECT_NE(error.find("MiB"), std::string::npos) << error;
  fs::remove(big);
}

}  // namespace
}  // namespace dockbench::io
