// The outputs of one command, written all or nothing, and never over what
// dockbench did not write (docs/bad-input.md, "Output safety").
//
// A command declares what it reads and what it will write before it reads
// anything, and Check() refuses, with one line naming the path:
// - an output that is an input (same path, or the same file by another
//   name: a link), or a folder output that holds an input;
// - a folder output that is the current folder or holds it, or that exists,
//   is not empty and is not a folder dockbench wrote (the manifest
//   `.dockbench-output` it leaves in each of its folders lists every file;
//   a folder holding anything else is not replaced);
// - a file output that is a folder, or whose folder does not exist;
// - two outputs at the same place, or one inside another's folder.
// Outputs are then staged beside their destination under short hidden
// names (so a valid long name stays valid) and Commit() moves them all into
// place; whatever goes wrong before or during Commit(), and whatever
// exception unwinds past the set, leaves the destinations as they were and
// removes what was staged.
//
// A file output names the file to replace: an existing regular file there is
// replaced only when dockbench wrote it (each file it writes carries the
// extended attribute user.dockbench.output, the files' counterpart of a
// folder's manifest; a copy, or a file edited into a new one, is the
// user's) or when the caller allows overwriting (--overwrite); it is
// replaced atomically and keeps its permission bits less the umask's; a
// new one gets 0666 less the umask; no file is ever made setuid, setgid or
// sticky. A link is followed and its target replaced, or created when the
// link dangles; the link itself is never replaced, and a link loop is refused.
// A device or pipe there (/dev/null, a FIFO) is written into, not replaced.
// "-" is the standard output, which at most one output may be. Devices,
// pipes and the standard output are written before any file is moved into
// place, so that a write that fails there leaves every other output as it was.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace dockbench::io {

class OutputSet {
 public:
  OutputSet() = default;
  ~OutputSet();  // discards what was staged and not committed
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // `what` names the option in errors ("-o", "--report"). "" is ignored; "-"
  // is the standard output for a file (at most one), ignored for the others.
  void AddInput(const std::string& path);
  void AddFile(const std::string& path, const std::string& what);
  void AddFolder(const std::string& path, const std::string& what);
  // Lets file outputs replace existing files dockbench did not write; `how`
  // names the way to ask for it in the refusal ("--overwrite").
  void AllowOverwrite(bool allow, std::string how = "--overwrite") {
    overwrite_ = allow;
    overwrite_how_ = std::move(how);
  }

  // Every rule above, for every declared path; false with *error naming the
  // option and the path.
  bool Check(std::string* error) const;

  // The contents of a declared file output ("-": of the standard output).
  bool StageFile(const std::string& path, const std::string& contents,
                 std::string* error);
  // A file to write a declared file output into, for an output too long to
  // hold in memory (a pose log of millions of frames): the caller writes and
  // closes it, and Commit() moves it into place. A file output's is staged
  // beside it; the standard output's or a device's is a spool file in the
  // temporary folder, copied out at commit and removed whatever happens.
  std::optional<std::string> StagingFile(const std::string& path, std::string* error);
  // The staging folder of a declared folder output, created on first use:
  // fill it, and Commit() moves it into place.
  std::optional<std::string> StagingFolder(const std::string& path, std::string* error);

  // Checks again (the run may have been long), writes the devices and the
  // standard output (into *standard_output; a "-" output without one fails),
  // then moves every staged output into place; on failure restores what was
  // there. Outputs never staged are left alone.
  bool Commit(const std::string& command, std::string* error,
              std::ostream* standard_output = nullptr);

  // Whether the last failure of StageFile or Commit was a write that failed
  // (a full disk, a device, a closed standard output) rather than a rule.
  bool write_failed() const { return write_failed_; }

  // The manifest's file name.
  static const char* ManifestName();
  // Whether the regular file at `path` carries dockbench's mark.
  static bool WrittenByDockbench(const std::string& path);

 private:
  struct Entry {
    std::string path, what;
    bool folder = false;
    std::string
        staged;  // staged file or folder ("" until staged); a special file's contents
    bool special = false;  // a device, pipe or the standard output: written at commit
    std::string spool;     // special, from StagingFile: its contents are this file's
    bool to_stdout = false;
    bool committed = false;
  };
  Entry* Find(const std::string& path, bool folder, std::string* error);
  std::optional<std::string> StageBeside(Entry* o, const std::filesystem::path& dest,
                                         const std::string& path, std::string* error);
  static bool WriteContents(const Entry& o, std::ostream* out);
  static void RemoveSpool(Entry* o);
  std::optional<std::filesystem::path> DestinationOf(const Entry& o, std::string* error);
  bool WriteManifests(const std::string& command, std::string* error);
  bool WriteStreams(std::ostream* standard_output, std::string* error);
  void Discard();

  std::vector<std::string> inputs_;
  std::vector<Entry> outputs_;
  std::vector<std::string>
      created_parents_;  // made for a folder output; removed again on failure
  bool write_failed_ = false;
  bool overwrite_ = false;
  std::string overwrite_how_ = "--overwrite";
};

}  // namespace dockbench::io
