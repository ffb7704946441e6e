// Small file helpers shared by every loader and writer.
#pragma once

#include <functional>
#include <optional>
#include <string>

namespace dockbench {

// Whole file as a string; nullopt with *error = "<path>: <reason>" on failure.
std::optional<std::string> ReadTextFile(const std::string& path, std::string* error);

// Writes to "<path>.tmp.<pid>" then renames over path, so readers never see a
// half-written file and a failed run leaves the old file (or none) behind.
bool WriteFileAtomically(const std::string& path, const std::string& contents,
                         std::string* error);

// The same for a folder: `fill` writes into a staging folder beside out_dir
// ("<out_dir>.partial.<pid>"), which replaces out_dir only when fill
// succeeds; on failure the staging folder is removed and out_dir is left
// as it was.
bool WriteDirectoryAtomically(const std::string& out_dir,
                              const std::function<bool(const std::string& staging_dir,
                                                       std::string* error)>& fill,
                              std::string* error);

// gnuplot for the report plots: whether `program` is on the PATH, and running
// it on `script` (a file name inside `dir`) with `dir` as working directory.
bool ProgramOnPath(const std::string& program);
bool RunGnuplot(const std::string& program, const std::string& dir, const std::string& script,
                std::string* error);

}  // namespace dockbench
