// Test helpers for what commands write: a file's bytes, a folder's whole
// tree, which compares equal only if nothing was added, removed or changed,
// and a stream that refuses every write.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <string>

namespace dockbench {

inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::map<std::string, std::string> Tree(const std::filesystem::path& dir) {
  std::map<std::string, std::string> t;
  // Links as links (a loop or a dangling one included), never followed.
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    t[e.path().lexically_relative(dir).string()] =
        e.is_symlink() ? "<link to " + std::filesystem::read_symlink(e).string() + ">"
        : e.is_regular_file() ? Slurp(e.path())
                              : "<dir>";
  return t;
}

// A stream whose every write fails, as the standard output into a full disk.
class FullStream : public std::ostream {
 public:
  FullStream() : std::ostream(&buf_) {}

 private:
  struct Buf : std::streambuf {
    int_type overflow(int_type) override { return traits_type::eof(); }
  } buf_;
};

}  // namespace dockbench
