// A times file: each camera frame's time for `pose --filter` on an image
// folder (`--times FILE`), where the files carry none. CSV with a header
// naming the columns `frame` (the file's name, as the pose output prints it)
// and `time_s` (seconds, finite); other columns are ignored; a frame given
// twice is refused. At most kMaxFrameTimes rows.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>

namespace dockbench::io {

constexpr std::size_t kMaxFrameTimes = 10000000;

std::optional<std::unordered_map<std::string, double>> ReadFrameTimesFile(
    const std::string& path, std::string* error);

}  // namespace dockbench::io
