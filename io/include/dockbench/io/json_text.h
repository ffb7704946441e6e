// JSON text of values whose strings may hold bytes that are not UTF-8.
//
// A Linux file name is bytes, and a layout name or study case id read from a
// file may be too; JSON's strings are Unicode, and nlohmann::json's dump()
// throws on such bytes. Every JSON output goes through JsonText, which writes
// each invalid byte as U+FFFD instead (docs/bad-input.md); the other
// outputs (YAML, CSV, Markdown, error lines) keep such names byte-exact.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace dockbench::io {

// j.dump(indent), with invalid UTF-8 replaced; *replaced (if given) says
// whether anything was.
std::string JsonText(const nlohmann::json& j, int indent = -1, bool* replaced = nullptr);

// Whether `text` is valid UTF-8 (what JsonText keeps as it is).
bool IsValidUtf8(const std::string& text);

// j as an int: a JSON integer within int's range, else std::runtime_error
// naming field. nlohmann's get<int>() casts a float or a larger number
// as it comes (1e60 to int is undefined behaviour; the fuzzers found it in
// a Dask worker's candidate JSON).
int JsonInt(const nlohmann::json& j, const char* field);

}  // namespace dockbench::io
