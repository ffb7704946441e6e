#include "dockbench/io/output_set.h"

#include <sys/stat.h>
#include <sys/xattr.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "dockbench/io/file_util.h"

namespace dockbench::io {
namespace {

namespace fs = std::filesystem;

// Absolute, with every link of the existing part resolved, so that two names
// of one place compare equal.
fs::path Resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) p = fs::absolute(path, ec).lexically_normal();
  return p;
}

// `inner` is `outer` or lies below it (component-wise, so /a/bc is not in /a/b).
bool IsWithin(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin(), o = outer.begin();
  for (; o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

// Where a file or folder output lands: `path` with every link resolved, the
// last one included even when its target does not exist yet, so that a
// dangling link's target is created and the link itself kept. nullopt with
// *why for a loop or a chain of more links than the kernel follows.
std::optional<fs::path> Destination(const std::string& path, std::string* why) {
  constexpr int kMaxLinks = 40;  // the kernel's own limit (ELOOP)
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  for (int hops = 0;; ++hops) {
    if (!fs::is_symlink(fs::symlink_status(p, ec)) || ec) break;
    if (hops == kMaxLinks) {
      *why = "is a link loop or a chain of more than " + std::to_string(kMaxLinks) +
             " links: not written";
      return std::nullopt;
    }
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) {
      *why = "cannot read the link: " + ec.message();
      return std::nullopt;
    }
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  return Resolved(p.string());
}

// The process's umask, read without changing it (umask(2) can only set it).
mode_t CurrentUmask() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("Umask:", 0) == 0)
      return static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8));
  const mode_t mask = ::umask(022);
  ::umask(mask);
  return mask;
}

// A replaced file keeps its permission bits, less what the umask takes and
// never setuid, setgid or sticky; a new file has what open(2) gives it (0666
// less the umask).
void KeepPermissions(const fs::path& old_file, const fs::path& staged) {
  struct stat st;
  if (::stat(old_file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return;
  ::chmod(staged.c_str(), (st.st_mode & 0777) & ~CurrentUmask());
}

bool SameFile(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 &&
         sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

// A device, pipe or socket: written into, never replaced.
bool IsSpecial(const fs::path& p) {
  std::error_code ec;
  const auto s = fs::status(p, ec);
  return !ec && fs::exists(s) && !fs::is_regular_file(s) && !fs::is_directory(s);
}

// Short hidden names beside the destination: a destination name that is
// valid (up to NAME_MAX) stays valid, whatever its length.
fs::path SiblingName(const fs::path& dest, std::size_t index, const char* suffix) {
  return dest.parent_path() / (".dockbench-" + std::to_string(::getpid()) + "-" +
                               std::to_string(index) + suffix);
}

// Every file and folder below `dir`, relative, links included as they are.
std::vector<std::string> Contents(const fs::path& dir, std::string* error) {
  std::vector<std::string> names;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    std::string name = it->path().lexically_relative(dir).generic_string();
    if (it->is_symlink(ec))
      name += " (link)";
    else if (it->is_directory(ec))
      name += "/";
    names.push_back(name);
  }
  if (ec && error) *error = dir.string() + ": cannot list: " + ec.message();
  std::sort(names.begin(), names.end());
  return names;
}

const char kManifest[] = ".dockbench-output";
// The mark of a file dockbench wrote; its value names the command.
const char kMarkAttribute[] = "user.dockbench.output";

// Set on the staged file, so that it arrives with the file. A file system
// without user attributes (some network mounts) leaves the file unmarked:
// a re-run then asks for --overwrite, which is the safe side.
void Mark(const fs::path& staged, const std::string& command) {
  const std::string value = command.empty() ? "dockbench" : "dockbench " + command;
  ::setxattr(staged.c_str(), kMarkAttribute, value.data(), value.size(), 0);
}

// Why the existing folder `dir` may not be replaced, or "" when it may:
// empty, or holding only what its manifest lists.
std::string WhyNotReplaceable(const fs::path& dir) {
  std::string error;
  const std::vector<std::string> names = Contents(dir, &error);
  if (!error.empty()) return error;
  if (names.empty()) return "";
  std::ifstream in(dir / kManifest);
  if (!in)
    return "exists, is not empty and was not written by dockbench (no " +
           std::string(kManifest) + "): not replaced; name a new folder";
  std::set<std::string> listed = {kManifest};
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    listed.insert(line);
    // The folders on the way to a listed file are dockbench's too.
    for (auto slash = line.find('/'); slash != std::string::npos;
         slash = line.find('/', slash + 1))
      listed.insert(line.substr(0, slash + 1));
  }
  for (const auto& n : names)
    if (!listed.count(n))
      return "holds '" + n +
             "', which dockbench did not write: not replaced; move it out or name a new "
             "folder";
  return "";
}

}  // namespace

const char* OutputSet::ManifestName() { return kManifest; }

bool OutputSet::WrittenByDockbench(const std::string& path) {
  char value[64];
  return ::getxattr(path.c_str(), kMarkAttribute, value, sizeof(value)) > 0;
}

OutputSet::~OutputSet() { Discard(); }

void OutputSet::AddInput(const std::string& path) {
  if (!path.empty() && path != "-") inputs_.push_back(path);
}

void OutputSet::AddFile(const std::string& path, const std::string& what) {
  if (path.empty()) return;
  Entry e;
  e.path = path;
  e.what = what;
  e.to_stdout = path == "-";
  outputs_.push_back(e);
}

void OutputSet::AddFolder(const std::string& path, const std::string& what) {
  if (path.empty() || path == "-") return;
  Entry e;
  e.path = path;
  e.what = what;
  e.folder = true;
  outputs_.push_back(e);
}

bool OutputSet::Check(std::string* error) const {
  auto fail = [&](const Entry& o, const std::string& why) {
    if (error) *error = (o.what.empty() ? "" : o.what + " ") + o.path + ": " + why;
    return false;
  };
  std::error_code ec;
  const fs::path cwd = Resolved(fs::current_path(ec).string());
  std::vector<fs::path> dests(outputs_.size());
  for (std::size_t k = 0; k < outputs_.size(); ++k) {
    const Entry& o = outputs_[k];
    if (o.to_stdout) {
      for (std::size_t j = 0; j < k; ++j)
        if (outputs_[j].to_stdout)
          return fail(o, "the standard output already carries " + outputs_[j].what +
                             ": at most one output may be '-'; give " + o.what +
                             " a file");
      continue;
    }
    std::string why;
    const auto dest = Destination(o.path, &why);
    if (!dest) return fail(o, why);
    dests[k] = *dest;
  }
  for (std::size_t k = 0; k < outputs_.size(); ++k) {
    const Entry& o = outputs_[k];
    if (o.to_stdout) continue;
    const fs::path& dest = dests[k];
    for (const auto& input : inputs_) {
      const fs::path in = Resolved(input);
      if (o.folder ? IsWithin(in, dest) : (in == dest || SameFile(input, o.path)))
        return fail(o, in == dest || !o.folder
                           ? "is also an input (" + input + "): not overwritten"
                           : "holds the input " + input + ": not replaced");
    }
    for (std::size_t j = 0; j < outputs_.size(); ++j) {
      if (j == k || outputs_[j].to_stdout) continue;
      const fs::path& other = dests[j];
      if (other == dest && j < k)
        return fail(o, "is also the output of " + outputs_[j].what);
      if (outputs_[j].folder && other != dest && IsWithin(dest, other))
        return fail(o, "lies inside the folder of " + outputs_[j].what);
    }
    const auto st = fs::status(dest, ec);
    const bool exists = !ec && fs::exists(st);
    if (o.folder) {
      if (IsWithin(cwd, dest))
        return fail(o, dest == cwd ? "is the current folder: not replaced"
                                   : "holds the current folder: not replaced");
      if (exists && !fs::is_directory(st)) return fail(o, "exists and is not a folder");
      if (exists) {
        const std::string why = WhyNotReplaceable(dest);
        if (!why.empty()) return fail(o, why);
      }
    } else {
      if (exists && fs::is_directory(st)) return fail(o, "is a folder, not a file");
      if (exists && fs::is_regular_file(st) && !overwrite_ &&
          !WrittenByDockbench(dest.string()))
        return fail(o, "exists and was not written by dockbench: not replaced (" +
                           overwrite_how_ + " replaces it)");
      const fs::path parent = dest.parent_path();
      if (!fs::is_directory(parent, ec))
        return fail(o, "folder " + parent.string() + " does not exist");
    }
  }
  return true;
}

OutputSet::Entry* OutputSet::Find(const std::string& path, bool folder,
                                  std::string* error) {
  for (auto& o : outputs_)
    if (o.path == path && o.folder == folder) return &o;
  if (error)
    *error = path + ": not a declared " + (folder ? "folder" : "file") +
             " output (a dockbench bug)";
  return nullptr;
}

std::optional<fs::path> OutputSet::DestinationOf(const Entry& o, std::string* error) {
  std::string why;
  const auto dest = Destination(o.path, &why);
  if (!dest && error) *error = (o.what.empty() ? "" : o.what + " ") + o.path + ": " + why;
  return dest;
}

bool OutputSet::StageFile(const std::string& path, const std::string& contents,
                          std::string* error) {
  write_failed_ = false;
  Entry* o = Find(path, false, error);
  if (!o) return false;
  if (o->to_stdout) {
    RemoveSpool(o);
    o->staged = contents;
    o->special = true;
    return true;
  }
  const auto dest = DestinationOf(*o, error);
  if (!dest) return false;
  if (IsSpecial(*dest)) {  // written at commit
    RemoveSpool(o);
    o->staged = contents;
    o->special = true;
    return true;
  }
  const auto staged = StageBeside(o, *dest, path, error);
  if (!staged) return false;
  std::ofstream out(*staged, std::ios::binary | std::ios::trunc);
  out << contents;
  out.flush();
  if (!out) {
    if (error) *error = path + ": write failed (disk full?)";
    write_failed_ = true;
    return false;
  }
  return true;
}

// The hidden file beside a file output's destination that Commit moves into
// place, made empty.
std::optional<std::string> OutputSet::StageBeside(Entry* o, const fs::path& dest,
                                                  const std::string& path,
                                                  std::string* error) {
  const fs::path tmp =
      SiblingName(dest, static_cast<std::size_t>(o - outputs_.data()), ".tmp");
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  if (!out) {
    if (error) *error = path + ": cannot write in " + dest.parent_path().string();
    return std::nullopt;
  }
  o->staged = tmp.string();
  return o->staged;
}

std::optional<std::string> OutputSet::StagingFile(const std::string& path,
                                                  std::string* error) {
  write_failed_ = false;
  Entry* o = Find(path, false, error);
  if (!o) return std::nullopt;
  std::optional<fs::path> dest;
  if (!o->to_stdout) {
    dest = DestinationOf(*o, error);
    if (!dest) return std::nullopt;
  }
  if (o->to_stdout || IsSpecial(*dest)) {
    if (o->spool.empty()) {
      std::string why;
      const auto spool = MakeTemporaryFile("dockbench-spool", &why);
      if (!spool) {
        if (error) *error = path + ": no spool file: " + why;
        return std::nullopt;
      }
      o->spool = *spool;
    }
    o->staged.clear();
    o->special = true;
    return o->spool;
  }
  return StageBeside(o, *dest, path, error);
}

std::optional<std::string> OutputSet::StagingFolder(const std::string& path,
                                                    std::string* error) {
  Entry* o = Find(path, true, error);
  if (!o) return std::nullopt;
  if (!o->staged.empty()) return o->staged;
  const auto resolved = DestinationOf(*o, error);
  if (!resolved) return std::nullopt;
  const fs::path dest = *resolved;
  std::error_code ec;
  // Missing parents are made (and removed again when nothing is committed).
  std::vector<fs::path> missing;
  for (fs::path p = dest.parent_path(); !p.empty() && !fs::exists(p, ec);
       p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (!fs::create_directory(*it, ec) && ec) {
      if (error)
        *error = o->what + " " + path + ": cannot create " + it->string() + ": " +
                 ec.message();
      return std::nullopt;
    }
    created_parents_.push_back(*it);
  }
  const fs::path staging =
      SiblingName(dest, static_cast<std::size_t>(o - outputs_.data()), ".partial");
  if (!fs::create_directory(staging, ec)) {
    if (error)
      *error = o->what + " " + path + ": cannot create a folder in " +
               dest.parent_path().string() + ": " + (ec ? ec.message() : "exists");
    return std::nullopt;
  }
  o->staged = staging.string();
  return o->staged;
}

bool OutputSet::WriteManifests(const std::string& command, std::string* error) {
  for (auto& o : outputs_) {
    if (!o.folder || o.staged.empty()) continue;
    std::string why;
    const std::vector<std::string> names = Contents(o.staged, &why);
    std::ofstream manifest(fs::path(o.staged) / kManifest);
    manifest << "# Written by `dockbench " << command
             << "`. dockbench replaces this folder only while it\n"
             << "# holds nothing but the files listed here.\n";
    for (const auto& n : names) manifest << n << "\n";
    manifest.flush();
    if (!why.empty() || !manifest) {
      if (error)
        *error = o.what + " " + o.path + ": " +
                 (why.empty() ? "cannot write the manifest" : why);
      write_failed_ = why.empty();
      return false;
    }
  }
  return true;
}

// A special output's contents, from memory or from its spool file.
bool OutputSet::WriteContents(const Entry& o, std::ostream* out) {
  if (o.spool.empty()) {
    *out << o.staged;
  } else {
    std::ifstream in(o.spool, std::ios::binary);
    if (!in) return false;
    if (in.peek() != std::ifstream::traits_type::eof()) *out << in.rdbuf();
  }
  out->flush();
  return static_cast<bool>(*out);
}

void OutputSet::RemoveSpool(Entry* o) {
  if (o->spool.empty()) return;
  std::error_code ec;
  fs::remove(o->spool, ec);
  o->spool.clear();
}

// Devices, pipes and the standard output cannot be staged and renamed: they
// are written first, so that a failed write leaves every file and folder
// output as it was.
bool OutputSet::WriteStreams(std::ostream* standard_output, std::string* error) {
  for (auto& o : outputs_) {
    if (!o.special) continue;
    bool ok;
    if (o.to_stdout) {
      if (!standard_output) {
        if (error) *error = o.what + " -: no standard output here; name a file";
        return false;
      }
      ok = WriteContents(o, standard_output);
    } else {
      const auto dest = DestinationOf(o, error);
      if (!dest) return false;
      std::ofstream out(*dest, std::ios::binary);
      ok = WriteContents(o, &out);
    }
    RemoveSpool(&o);
    if (!ok) {
      if (error)
        *error = (o.what.empty() ? "" : o.what + " ") +
                 (o.to_stdout ? std::string("- (the standard output)") : o.path) +
                 ": write failed (disk full, or the reader gone?)";
      write_failed_ = true;
      return false;
    }
    o.committed = true;
  }
  return true;
}

bool OutputSet::Commit(const std::string& command, std::string* error,
                       std::ostream* standard_output) {
  write_failed_ = false;
  if (!Check(error) || !WriteManifests(command, error) ||
      !WriteStreams(standard_output, error)) {
    Discard();
    return false;
  }
  struct Move {
    Entry* entry;
    fs::path dest, backup;
  };
  std::vector<Move> done;
  auto roll_back = [&](const std::string& why) {
    std::error_code ignored;
    for (auto it = done.rbegin(); it != done.rend(); ++it) {
      if (it->entry->committed) {
        fs::rename(it->dest, it->entry->staged,
                   ignored);  // staged again, removed by Discard
        it->entry->committed = false;
      }
      if (!it->backup.empty()) fs::rename(it->backup, it->dest, ignored);
    }
    if (error) *error = why;
    Discard();
    return false;
  };
  std::error_code ec;
  for (std::size_t k = 0; k < outputs_.size(); ++k) {
    Entry& o = outputs_[k];
    if (o.staged.empty() || o.special) continue;
    std::string why;
    const auto dest = Destination(o.path, &why);
    if (!dest) return roll_back(o.what + " " + o.path + ": " + why);
    Move m{&o, *dest, {}};
    if (!o.folder) Mark(o.staged, command);
    if (fs::exists(fs::symlink_status(m.dest, ec))) {
      m.backup = SiblingName(m.dest, k, ".old");
      if (!o.folder) KeepPermissions(m.dest, o.staged);
      fs::rename(m.dest, m.backup, ec);
      if (ec)
        return roll_back(o.what + " " + o.path +
                         ": cannot move the old one aside: " + ec.message());
    }
    done.push_back(m);
    fs::rename(o.staged, m.dest, ec);
    if (ec)
      return roll_back(o.what + " " + o.path +
                       ": cannot move into place: " + ec.message());
    o.committed = true;
  }
  for (const auto& m : done)
    if (!m.backup.empty()) fs::remove_all(m.backup, ec);  // checked above: replaceable
  created_parents_.clear();
  return true;
}

void OutputSet::Discard() {
  std::error_code ec;
  for (auto& o : outputs_) {
    RemoveSpool(&o);
    if (o.staged.empty() || o.committed) continue;
    if (!o.special) fs::remove_all(o.staged, ec);
    o.staged.clear();
  }
  for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it)
    fs::remove(*it, ec);  // if empty
  created_parents_.clear();
}

}  // namespace dockbench::io
