#include "dockbench/io/observations_io.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unordered_set>

#include "dockbench/io/file_util.h"
#include "json_util.h"

namespace dockbench::io {
namespace {

constexpr double kMaxPixel = 1e7;

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

bool ParseDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();  // all of it: a NUL inside is not the end
}

bool ParseInt(const std::string& s, int* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  const long x = std::strtol(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || x < INT32_MIN || x > INT32_MAX) return false;
  *v = static_cast<int>(x);
  return true;
}

// Groups rows by frame in order of first appearance and rejects repeated ids.
class FrameCollector {
 public:
  bool Add(const std::string& frame, int id, const Eigen::Vector2d& px,
           std::string* why) {
    auto it = index_.find(frame);
    if (it == index_.end()) {
      it = index_.emplace(frame, frames_.size()).first;
      frames_.push_back({frame, {}, {}});
      ids_.emplace_back();
    }
    FrameObservation& f = frames_[it->second];
    if (!ids_[it->second].insert(id).second) {
      *why =
          "landmark id " + std::to_string(id) + " given twice in frame '" + frame + "'";
      return false;
    }
    f.landmark_ids.push_back(id);
    f.pixels_px.push_back(px);
    return true;
  }
  std::vector<FrameObservation> Take() { return std::move(frames_); }

 private:
  std::map<std::string, std::size_t> index_;
  std::vector<FrameObservation> frames_;
  std::vector<std::unordered_set<int>> ids_;  // per frame: a repeat is found in O(1)
};

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return s;
}

}  // namespace

std::optional<std::vector<FrameObservation>> ParseObservationsCsv(
    const std::string& text, const std::string& source, std::string* error) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  int col_frame = -1, col_id = -1, col_u = -1, col_v = -1;
  std::size_t num_cols = 0;
  FrameCollector frames;
  auto fail = [&](const std::string& what) {
    if (error) *error = source + ":" + std::to_string(line_no) + ": " + what;
    return std::nullopt;
  };
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto cells = SplitCsvLine(t);
    if (col_frame < 0) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const std::string c = Lower(cells[i]);
        if (c == "frame" || c == "frame_id") col_frame = static_cast<int>(i);
        if (c == "id" || c == "landmark" || c == "landmark_id")
          col_id = static_cast<int>(i);
        if (c == "u" || c == "u_px") col_u = static_cast<int>(i);
        if (c == "v" || c == "v_px") col_v = static_cast<int>(i);
      }
      if (col_frame < 0 || col_id < 0 || col_u < 0 || col_v < 0)
        return fail("header must name the columns frame, id, u, v");
      num_cols = cells.size();
      continue;
    }
    if (cells.size() != num_cols)
      return fail("expected " + std::to_string(num_cols) + " columns, got " +
                  std::to_string(cells.size()));
    int id;
    double u, v;
    if (cells[col_frame].empty()) return fail("column 'frame': empty");
    if (!ParseInt(cells[col_id], &id))
      return fail("column 'id': not an integer: '" + cells[col_id] + "'");
    if (!ParseDouble(cells[col_u], &u))
      return fail("column 'u': not a number: '" + cells[col_u] + "'");
    if (!ParseDouble(cells[col_v], &v))
      return fail("column 'v': not a number: '" + cells[col_v] + "'");
    if (!std::isfinite(u) || !std::isfinite(v))
      return fail("columns 'u', 'v': must be finite");
    if (std::abs(u) > kMaxPixel || std::abs(v) > kMaxPixel)
      return fail("columns 'u', 'v': beyond 1e7 px");
    std::string why;
    if (!frames.Add(cells[col_frame], id, {u, v}, &why)) return fail(why);
  }
  if (col_frame < 0) {
    if (error) *error = source + ": empty file (expected a header frame,id,u,v)";
    return std::nullopt;
  }
  auto out = frames.Take();
  if (out.empty()) {
    if (error) *error = source + ": no observation rows";
    return std::nullopt;
  }
  return out;
}

std::optional<std::vector<FrameObservation>> ParseObservationsJsonLines(
    const std::string& text, const std::string& source, std::string* error) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  FrameCollector frames;
  auto fail = [&](const std::string& what) {
    if (error) *error = source + ":" + std::to_string(line_no) + ": " + what;
    return std::nullopt;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (Trim(line).empty()) continue;
    std::string duplicate;
    const nlohmann::json j = json_util::ParseRejectingDuplicateKeys(line, &duplicate);
    if (!duplicate.empty())
      return fail("key '" + duplicate + "' given twice in one object");
    if (j.is_discarded()) return fail("malformed JSON");
    if (!j.is_object()) return fail("expected a JSON object per line");
    if (!j.contains("frame")) return fail("field 'frame': missing");
    std::string frame;
    if (j["frame"].is_string())
      frame = j["frame"].get<std::string>();
    else if (j["frame"].is_number_integer())
      frame = std::to_string(j["frame"].get<long long>());
    else
      return fail("field 'frame': expected a string or an integer");
    if (!j.contains("pixels") || !j["pixels"].is_object())
      return fail("field 'pixels': expected an object {\"<id>\": [u, v]}");
    if (j["pixels"].empty()) return fail("field 'pixels': empty");
    for (const auto& [key, value] : j["pixels"].items()) {
      int id;
      if (!ParseInt(key, &id))
        return fail("field 'pixels': key '" + key + "' is not an integer id");
      if (!value.is_array() || value.size() != 2 || !value[0].is_number() ||
          !value[1].is_number())
        return fail("field 'pixels." + key + "': expected [u, v]");
      const double u = value[0].get<double>(), v = value[1].get<double>();
      if (!std::isfinite(u) || !std::isfinite(v))
        return fail("field 'pixels." + key + "': not finite");
      if (std::abs(u) > kMaxPixel || std::abs(v) > kMaxPixel)
        return fail("field 'pixels." + key + "': beyond 1e7 px");
      std::string why;
      if (!frames.Add(frame, id, {u, v}, &why)) return fail(why);
    }
  }
  auto out = frames.Take();
  if (out.empty()) {
    if (error) *error = source + ": no frames";
    return std::nullopt;
  }
  return out;
}

std::optional<std::vector<FrameObservation>> ReadObservationsFile(const std::string& path,
                                                                  std::string* error) {
  const auto text = ReadTextFile(path, error);
  if (!text) return std::nullopt;
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : Lower(path.substr(dot + 1));
  if (ext == "csv") return ParseObservationsCsv(*text, path, error);
  if (ext == "jsonl" || ext == "ndjson" || ext == "json")
    return ParseObservationsJsonLines(*text, path, error);
  if (error) *error = path + ": unknown observation format (use .csv or .jsonl)";
  return std::nullopt;
}

std::string ObservationsToCsv(const std::vector<FrameObservation>& frames) {
  std::ostringstream ss;
  ss << std::setprecision(12) << "frame,id,u,v\n";
  for (const auto& f : frames)
    for (std::size_t i = 0; i < f.landmark_ids.size(); ++i)
      ss << f.frame_id << "," << f.landmark_ids[i] << "," << f.pixels_px[i].x() << ","
         << f.pixels_px[i].y() << "\n";
  return ss.str();
}

}  // namespace dockbench::io
