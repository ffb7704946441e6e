#include "dockbench/pose/file_util.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

namespace dockbench {

std::optional<std::string> ReadTextFile(const std::string& path, std::string* error) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    if (error) *error = path + ": " + std::strerror(errno);
    return std::nullopt;
  }
  if (S_ISDIR(st.st_mode)) {
    if (error) *error = path + ": is a directory";
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = path + ": cannot open for reading";
    return std::nullopt;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    if (error) *error = path + ": read error";
    return std::nullopt;
  }
  return ss.str();
}

bool WriteFileAtomically(const std::string& path, const std::string& contents,
                         std::string* error) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      if (error) *error = path + ": cannot open for writing: " + std::strerror(errno);
      return false;
    }
    out << contents;
    out.flush();
    if (!out) {
      if (error) *error = path + ": write failed";
      out.close();
      std::remove(tmp.c_str());
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    if (error) *error = path + ": rename failed: " + std::strerror(errno);
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

namespace {
std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

bool WriteDirectoryAtomically(
    const std::string& out_dir,
    const std::function<bool(const std::string& staging_dir, std::string* error)>& fill,
    std::string* error) {
  namespace fs = std::filesystem;
  const fs::path final_dir = fs::path(out_dir).lexically_normal();
  const fs::path staging = final_dir.string() + ".partial." + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(staging, ec);
  fs::create_directories(staging, ec);
  if (ec) {
    if (error) *error = staging.string() + ": cannot create: " + ec.message();
    return false;
  }
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    return false;
  };
  std::string why;
  if (!fill(staging.string(), &why)) return fail(why);
  fs::remove_all(final_dir, ec);
  if (ec) return fail(final_dir.string() + ": cannot replace: " + ec.message());
  fs::rename(staging, final_dir, ec);
  if (ec) return fail(final_dir.string() + ": cannot rename into place: " + ec.message());
  return true;
}

bool ProgramOnPath(const std::string& program) {
  const std::string cmd = "command -v " + ShellQuote(program) + " > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

bool RunGnuplot(const std::string& program, const std::string& dir, const std::string& script,
                std::string* error) {
  const std::string cmd = "cd " + ShellQuote(dir) + " && " + ShellQuote(program) + " " +
                          ShellQuote(script) + " > /dev/null 2>&1";
  if (std::system(cmd.c_str()) == 0) return true;
  if (error) *error = "gnuplot failed on " + (std::filesystem::path(dir) / script).string();
  return false;
}

}  // namespace dockbench
