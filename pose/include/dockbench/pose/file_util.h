// Small file helpers shared by every loader and writer.
#pragma once

#include <optional>
#include <string>

namespace dockbench {

// Whole file as a string; nullopt with *error = "<path>: <reason>" on failure.
std::optional<std::string> ReadTextFile(const std::string& path, std::string* error);

// Writes to "<path>.tmp.<pid>" then renames over path, so readers never see a
// half-written file and a failed run leaves the old file (or none) behind.
bool WriteFileAtomically(const std::string& path, const std::string& contents,
                         std::string* error);

}  // namespace dockbench
