// Small file helpers shared by every loader and writer.
#pragma once

#include <cstdint>
#include <functional>
#include <istream>
#include <memory>
#include <optional>
#include <string>

namespace dockbench::io {

// The largest input file any loader reads (a study of 50,000 cases is ~12 MB).
constexpr std::uint64_t kMaxInputFileBytes = 64ull << 20;

// Whole file as a string; nullopt with *error = "<path>: <reason>" on failure:
// missing, a folder, not a regular file (/dev/zero, a pipe), or larger than
// max_bytes (a loader whose parser needs many times its input in memory
// gives a smaller cap).
std::optional<std::string> ReadTextFile(const std::string& path, std::string* error,
                                        std::uint64_t max_bytes = kMaxInputFileBytes);

// The file opened for a reader that streams it (no size cap: the reader
// bounds what it holds); nullptr with *error as ReadTextFile's when it is
// missing, a folder, not a regular file, or cannot be opened.
std::unique_ptr<std::istream> OpenInputFile(const std::string& path, std::string* error);

// A new empty file of dockbench's in the temporary folder ($TMPDIR), named
// from `prefix` ("dockbench-spool"); nullopt and *error when it cannot be
// made. The caller removes it.
std::optional<std::string> MakeTemporaryFile(const std::string& prefix,
                                             std::string* error);

// ASCII letters lowered (file extensions, CSV headers).
std::string LowerAscii(std::string text);

// One output written under the rules of OutputSet (output_set.h): staged
// beside path, then renamed over it, so readers never see a half-written
// file and a failed run leaves the old file (or none) behind. Commands with
// inputs or several outputs use an OutputSet themselves.
// An existing file dockbench did not write is replaced only with overwrite
// (refused naming `overwrite_how`, e.g. "pass overwrite=True to replace it").
bool WriteFileAtomically(const std::string& path, const std::string& contents,
                         std::string* error, bool overwrite = false,
                         const std::string& overwrite_how = "--overwrite");

// The same for a folder: `fill` writes into a staging folder beside out_dir,
// which replaces out_dir only when fill succeeds and out_dir is absent,
// empty or a folder dockbench wrote (OutputSet's rules); on failure the
// staging folder is removed and out_dir is left as it was.
bool WriteDirectoryAtomically(
    const std::string& out_dir,
    const std::function<bool(const std::string& staging_dir, std::string* error)>& fill,
    std::string* error);

// gnuplot for the report plots: whether `program` is on the PATH, and running
// it on `script` (a file name inside `dir`) with `dir` as working directory.
bool ProgramOnPath(const std::string& program);
bool RunGnuplot(const std::string& program, const std::string& dir,
                const std::string& script, std::string* error);

}  // namespace dockbench::io
