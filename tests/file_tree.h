// Test helpers for what commands write: a file's bytes, and a folder's whole
// tree, which compares equal only if nothing was added, removed or changed.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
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

}  // namespace dockbench
