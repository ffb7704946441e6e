#include "dockbench/io/frame_times.h"

#include <cmath>
#include <istream>

#include "csv_cells.h"
#include "dockbench/io/file_util.h"

namespace dockbench::io {

std::optional<std::unordered_map<std::string, double>> ReadFrameTimesFile(
    const std::string& path, std::string* error) {
  auto in = OpenInputFile(path, error);
  if (!in) return std::nullopt;
  auto fail = [&](int line, const std::string& why) {
    *error = path + ":" + std::to_string(line) + ": " + why;
    return std::nullopt;
  };
  std::string line;
  int frame_col = -1, time_col = -1, n = 0;
  if (!std::getline(*in, line)) return fail(1, "empty: expected a header frame,time_s");
  ++n;
  const auto header = internal::SplitCsvLine(line);
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "frame") frame_col = static_cast<int>(i);
    if (header[i] == "time_s") time_col = static_cast<int>(i);
  }
  if (frame_col < 0 || time_col < 0)
    return fail(1, "the header must name the columns frame and time_s");
  std::unordered_map<std::string, double> times;
  // 16 MB lines at most: a file without newlines cannot fill the memory.
  while (in->good() && std::getline(*in, line)) {
    ++n;
    if (line.size() > (16u << 20)) return fail(n, "line longer than 16 MB");
    if (internal::Trim(line).empty()) continue;
    const auto cells = internal::SplitCsvLine(line);
    if (static_cast<int>(cells.size()) <= std::max(frame_col, time_col))
      return fail(n, "expected the columns frame and time_s");
    double t = 0.0;
    if (!internal::ParseDouble(cells[time_col], &t))
      return fail(n, "column 'time_s': not a number: '" + cells[time_col] + "'");
    if (!std::isfinite(t)) return fail(n, "column 'time_s': must be finite");
    if (times.size() >= kMaxFrameTimes)
      return fail(n, "more than " + std::to_string(kMaxFrameTimes) + " frames");
    if (!times.emplace(cells[frame_col], t).second)
      return fail(n, "frame '" + cells[frame_col] + "' is given twice");
  }
  if (times.empty()) return fail(n, "no frames");
  return times;
}

}  // namespace dockbench::io
