#include "dockbench/io/file_util.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dockbench/io/output_set.h"

namespace dockbench::io {

namespace {

// The checks before a file is opened (opening a pipe would wait for a
// writer); its size in *bytes.
bool CheckInputFile(const std::string& path, std::uint64_t* bytes, std::string* error) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    if (error) *error = path + ": " + std::strerror(errno);
    return false;
  }
  if (S_ISDIR(st.st_mode)) {
    if (error) *error = path + ": is a directory";
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    if (error) *error = path + ": not a regular file (a device, pipe or socket)";
    return false;
  }
  *bytes = static_cast<std::uint64_t>(st.st_size);
  return true;
}

}  // namespace

std::unique_ptr<std::istream> OpenInputFile(const std::string& path, std::string* error) {
  std::uint64_t bytes = 0;
  if (!CheckInputFile(path, &bytes, error)) return nullptr;
  auto in = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*in) {
    if (error) *error = path + ": cannot open for reading";
    return nullptr;
  }
  return in;
}

std::optional<std::string> MakeTemporaryFile(const std::string& prefix,
                                             std::string* error) {
  std::error_code ec;
  std::string name =
      (std::filesystem::temp_directory_path(ec) / (prefix + "-XXXXXX")).string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    if (error) *error = "cannot make a file in the temporary folder (" + name + ")";
    return std::nullopt;
  }
  ::close(fd);
  return name;
}

std::string LowerAscii(std::string text) {
  for (char& c : text)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return text;
}

std::optional<std::string> ReadTextFile(const std::string& path, std::string* error,
                                        std::uint64_t max_bytes) {
  std::uint64_t bytes = 0;
  if (!CheckInputFile(path, &bytes, error)) return std::nullopt;
  if (bytes > max_bytes) {
    if (error)
      *error = path + ": " + std::to_string(bytes) + " bytes, more than the " +
               std::to_string(max_bytes >> 20) + " MiB this file may have";
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = path + ": cannot open for reading";
    return std::nullopt;
  }
  // Read at most the size found even if the file grows meanwhile.
  std::string text(static_cast<std::size_t>(bytes), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) {
    if (error) *error = path + ": read error";
    return std::nullopt;
  }
  return text;
}

bool WriteFileAtomically(const std::string& path, const std::string& contents,
                         std::string* error, bool overwrite,
                         const std::string& overwrite_how) {
  OutputSet outputs;
  outputs.AddFile(path, "");
  outputs.AllowOverwrite(overwrite, overwrite_how);
  return outputs.Check(error) && outputs.StageFile(path, contents, error) &&
         outputs.Commit("", error);
}

bool WriteDirectoryAtomically(
    const std::string& out_dir,
    const std::function<bool(const std::string& staging_dir, std::string* error)>& fill,
    std::string* error) {
  OutputSet outputs;
  outputs.AddFolder(out_dir, "");
  if (!outputs.Check(error)) return false;
  const auto staging = outputs.StagingFolder(out_dir, error);
  return staging && fill(*staging, error) && outputs.Commit("", error);
}

namespace {
std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

bool ProgramOnPath(const std::string& program) {
  const std::string cmd = "command -v " + ShellQuote(program) + " > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

bool RunGnuplot(const std::string& program, const std::string& dir,
                const std::string& script, std::string* error) {
  const std::string cmd = "cd " + ShellQuote(dir) + " && " + ShellQuote(program) + " " +
                          ShellQuote(script) + " > /dev/null 2>&1";
  if (std::system(cmd.c_str()) == 0) return true;
  if (error)
    *error = "gnuplot failed on " + (std::filesystem::path(dir) / script).string();
  return false;
}

}  // namespace dockbench::io
