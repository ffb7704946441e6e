#include "dockbench/io/observations_io.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unordered_set>

#include "csv_cells.h"
#include "dockbench/io/file_util.h"
#include "json_util.h"

namespace dockbench::io {
namespace {

constexpr double kMaxPixel = 1e7;

using internal::ParseDouble;
using internal::ParseInt;
using internal::SplitCsvLine;
using internal::Trim;

// A line longer than this is refused (a CSV row is a few dozen bytes; a JSON
// line one frame), so that a file without newlines cannot fill the memory.
constexpr std::size_t kMaxLineBytes = 16u << 20;
// Rows of one frame at most (a frame is held whole while it is read).
constexpr std::size_t kMaxRowsPerFrame = 1000000;
// Finished frames' hashes kept unsorted before they are merged.
constexpr std::size_t kRecentFrames = 4096;

std::uint64_t FrameHash(const std::string& frame) {
  // FNV-1a, 64 bits: a frame id is found again by its hash alone.
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : frame) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::optional<std::vector<FrameObservation>> Collect(ObservationStream stream,
                                                     std::string* error) {
  std::vector<FrameObservation> frames;
  FrameObservation f;
  std::string why;
  while (stream.Next(&f, &why)) frames.push_back(std::move(f));
  if (!why.empty()) {
    if (error) *error = why;
    return std::nullopt;
  }
  return frames;
}

}  // namespace

ObservationStream::ObservationStream(std::unique_ptr<std::istream> in, Format format,
                                     std::string source)
    : in_(std::move(in)), format_(format), source_(std::move(source)) {}

std::unique_ptr<ObservationStream> ObservationStream::Open(const std::string& path,
                                                           std::string* error) {
  const auto dot = path.find_last_of('.');
  const std::string ext =
      dot == std::string::npos ? "" : LowerAscii(path.substr(dot + 1));
  Format format;
  if (ext == "csv") {
    format = Format::kCsv;
  } else if (ext == "jsonl" || ext == "ndjson" || ext == "json") {
    format = Format::kJsonLines;
  } else {
    if (error) *error = path + ": unknown observation format (use .csv or .jsonl)";
    return nullptr;
  }
  auto in = OpenInputFile(path, error);
  if (!in) return nullptr;
  return std::make_unique<ObservationStream>(std::move(in), format, path);
}

bool ObservationStream::ReadLine(std::string* line, std::string* why) {
  line->clear();
  std::streambuf* buf = in_->rdbuf();
  bool any = false;
  for (int c = buf->sbumpc(); c != std::char_traits<char>::eof(); c = buf->sbumpc()) {
    any = true;
    if (c == '\n') break;
    if (line->size() >= kMaxLineBytes) {
      *why = "a line longer than 16 MiB";
      return false;
    }
    line->push_back(static_cast<char>(c));
  }
  if (!any) return false;
  ++line_no_;
  return true;
}

bool ObservationStream::Seen(const std::string& frame_id) const {
  const std::uint64_t h = FrameHash(frame_id);
  return seen_recent_.count(h) ||
         std::binary_search(seen_sorted_.begin(), seen_sorted_.end(), h);
}

// A finished frame's id, kept as its hash; the recent ones are merged into
// the sorted list a few thousand at a time.
void ObservationStream::Remember(const std::string& frame_id) {
  seen_recent_.insert(FrameHash(frame_id));
  if (seen_recent_.size() < kRecentFrames) return;
  std::vector<std::uint64_t> recent(seen_recent_.begin(), seen_recent_.end());
  std::sort(recent.begin(), recent.end());
  std::vector<std::uint64_t> all;
  all.reserve(seen_sorted_.size() + recent.size());
  std::merge(seen_sorted_.begin(), seen_sorted_.end(), recent.begin(), recent.end(),
             std::back_inserter(all));
  seen_sorted_.swap(all);
  seen_recent_.clear();
}

bool ObservationStream::Add(FrameObservation* f, int id, const Eigen::Vector2d& px,
                            std::string* why) {
  if (!ids_.insert(id).second) {
    *why = "landmark id " + std::to_string(id) + " given twice in frame '" + f->frame_id +
           "'";
    return false;
  }
  if (f->landmark_ids.size() >= kMaxRowsPerFrame) {
    *why = "frame '" + f->frame_id + "': more than 1e6 landmarks";
    return false;
  }
  f->landmark_ids.push_back(id);
  f->pixels_px.push_back(px);
  return true;
}

bool ObservationStream::ReadRecord(Record* record, std::string* why) {
  record->pixels.clear();
  return format_ == Format::kCsv ? ReadCsvRecord(record, why)
                                 : ReadJsonRecord(record, why);
}

// The next data row (the header read first); false at the end or, with
// *why, on a bad row.
bool ObservationStream::ReadCsvRecord(Record* record, std::string* why) {
  std::string line;
  while (ReadLine(&line, why)) {
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto cells = SplitCsvLine(t);
    if (col_frame_ < 0) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const std::string c = LowerAscii(cells[i]);
        if (c == "frame" || c == "frame_id") col_frame_ = static_cast<int>(i);
        if (c == "id" || c == "landmark" || c == "landmark_id")
          col_id_ = static_cast<int>(i);
        if (c == "u" || c == "u_px") col_u_ = static_cast<int>(i);
        if (c == "v" || c == "v_px") col_v_ = static_cast<int>(i);
        if (c == "time_s") col_time_ = static_cast<int>(i);
      }
      if (col_frame_ < 0 || col_id_ < 0 || col_u_ < 0 || col_v_ < 0) {
        *why = "header must name the columns frame, id, u, v";
        return false;
      }
      num_cols_ = cells.size();
      continue;
    }
    if (cells.size() != num_cols_) {
      *why = "expected " + std::to_string(num_cols_) + " columns, got " +
             std::to_string(cells.size());
      return false;
    }
    int id = 0;
    double u = 0.0, v = 0.0;
    if (cells[col_frame_].empty()) {
      *why = "column 'frame': empty";
    } else if (!ParseInt(cells[col_id_], &id)) {
      *why = "column 'id': not an integer: '" + cells[col_id_] + "'";
    } else if (!ParseDouble(cells[col_u_], &u)) {
      *why = "column 'u': not a number: '" + cells[col_u_] + "'";
    } else if (!ParseDouble(cells[col_v_], &v)) {
      *why = "column 'v': not a number: '" + cells[col_v_] + "'";
    } else if (!std::isfinite(u) || !std::isfinite(v)) {
      *why = "columns 'u', 'v': must be finite";
    } else if (std::abs(u) > kMaxPixel || std::abs(v) > kMaxPixel) {
      *why = "columns 'u', 'v': beyond 1e7 px";
    }
    double time_s = 0.0;
    if (why->empty() && col_time_ >= 0) {
      if (!ParseDouble(cells[col_time_], &time_s))
        *why = "column 'time_s': not a number: '" + cells[col_time_] + "'";
      else if (!std::isfinite(time_s))
        *why = "column 'time_s': must be finite";
      else
        record->time_s = time_s;
    }
    if (!why->empty()) return false;
    record->frame = cells[col_frame_];
    record->pixels.emplace_back(id, Eigen::Vector2d(u, v));
    return true;
  }
  return false;
}

// The next non-blank line; false at the end or, with *why, on a bad line.
bool ObservationStream::ReadJsonRecord(Record* record, std::string* why) {
  std::string line;
  do {
    if (!ReadLine(&line, why)) return false;
  } while (Trim(line).empty());
  std::string duplicate;
  const nlohmann::json j = json_util::ParseRejectingDuplicateKeys(line, &duplicate);
  if (!duplicate.empty()) {
    *why = "key '" + duplicate + "' given twice in one object";
  } else if (j.is_discarded()) {
    *why = "malformed JSON";
  } else if (!j.is_object()) {
    *why = "expected a JSON object per line";
  } else if (!j.contains("frame")) {
    *why = "field 'frame': missing";
  } else if (!j["frame"].is_string() && !j["frame"].is_number_integer()) {
    *why = "field 'frame': expected a string or an integer";
  } else if (!j.contains("pixels") || !j["pixels"].is_object()) {
    *why = "field 'pixels': expected an object {\"<id>\": [u, v]}";
  } else if (j["pixels"].empty()) {
    *why = "field 'pixels': empty";
  } else if (j.contains("time_s") &&
             (!j["time_s"].is_number() || !std::isfinite(j["time_s"].get<double>()))) {
    *why = "field 'time_s': expected a finite number (seconds)";
  } else if (json_times_ && *json_times_ != j.contains("time_s")) {
    *why = *json_times_
               ? "field 'time_s': missing (the first frame gave one: all or none)"
               : "field 'time_s': the first frame gave none (all or none)";
  }
  if (!why->empty()) return false;
  json_times_ = j.contains("time_s");
  if (*json_times_) record->time_s = j["time_s"].get<double>();
  record->frame = j["frame"].is_string() ? j["frame"].get<std::string>()
                                         : std::to_string(j["frame"].get<long long>());
  for (const auto& [key, value] : j["pixels"].items()) {
    int id;
    if (!ParseInt(key, &id)) {
      *why = "field 'pixels': key '" + key + "' is not an integer id";
      return false;
    }
    if (!value.is_array() || value.size() != 2 || !value[0].is_number() ||
        !value[1].is_number()) {
      *why = "field 'pixels." + key + "': expected [u, v]";
      return false;
    }
    const double u = value[0].get<double>(), v = value[1].get<double>();
    if (!std::isfinite(u) || !std::isfinite(v)) {
      *why = "field 'pixels." + key + "': not finite";
      return false;
    }
    if (std::abs(u) > kMaxPixel || std::abs(v) > kMaxPixel) {
      *why = "field 'pixels." + key + "': beyond 1e7 px";
      return false;
    }
    record->pixels.emplace_back(id, Eigen::Vector2d(u, v));
  }
  return true;
}

// The records of one frame, up to the first of the next (kept as pending).
bool ObservationStream::NextFrame(FrameObservation* f, std::string* why) {
  if (!has_pending_ && !ReadRecord(&pending_, why)) return false;
  has_pending_ = false;
  if (Seen(pending_.frame)) {
    *why = "frame '" + pending_.frame +
           "' appears again after other frames (a frame's rows must be together)";
    return false;
  }
  *f = {pending_.frame, {}, {}, pending_.time_s};
  ids_.clear();
  Record record = std::move(pending_);
  while (true) {
    if (record.time_s != f->time_s) {
      *why = "column 'time_s': frame '" + f->frame_id + "' gives two times";
      return false;
    }
    for (const auto& [id, px] : record.pixels)
      if (!Add(f, id, px, why)) return false;
    if (!ReadRecord(&record, why)) return why->empty();
    if (record.frame != f->frame_id) {
      pending_ = std::move(record);
      has_pending_ = true;
      return true;
    }
  }
}

bool ObservationStream::Next(FrameObservation* frame, std::string* error) {
  error->clear();
  std::string why;
  const bool got = NextFrame(frame, &why);
  if (!why.empty()) {
    *error = source_ + ":" + std::to_string(line_no_) + ": " + why;
    return false;
  }
  if (got) {
    Remember(frame->frame_id);
    ++frames_read_;
    return true;
  }
  if (frames_read_ == 0) {
    if (format_ == Format::kCsv)
      *error = col_frame_ < 0 ? source_ + ": empty file (expected a header frame,id,u,v)"
                              : source_ + ": no observation rows";
    else
      *error = source_ + ": no frames";
  }
  return false;
}

std::optional<std::vector<FrameObservation>> ParseObservationsCsv(
    const std::string& text, const std::string& source, std::string* error) {
  return Collect(ObservationStream(std::make_unique<std::istringstream>(text),
                                   ObservationStream::Format::kCsv, source),
                 error);
}

std::optional<std::vector<FrameObservation>> ParseObservationsJsonLines(
    const std::string& text, const std::string& source, std::string* error) {
  return Collect(ObservationStream(std::make_unique<std::istringstream>(text),
                                   ObservationStream::Format::kJsonLines, source),
                 error);
}

std::optional<std::vector<FrameObservation>> ReadObservationsFile(const std::string& path,
                                                                  std::string* error) {
  auto stream = ObservationStream::Open(path, error);
  if (!stream) return std::nullopt;
  return Collect(std::move(*stream), error);
}

std::string ObservationsToCsv(const std::vector<FrameObservation>& frames) {
  std::ostringstream ss;
  // The times when the frames give them (the format's all or none).
  const bool times = !frames.empty() && frames.front().time_s.has_value();
  ss << std::setprecision(12) << "frame,id,u,v" << (times ? ",time_s" : "") << "\n";
  for (const auto& f : frames)
    for (std::size_t i = 0; i < f.landmark_ids.size(); ++i) {
      ss << f.frame_id << "," << f.landmark_ids[i] << "," << f.pixels_px[i].x() << ","
         << f.pixels_px[i].y();
      if (times) ss << "," << f.time_s.value_or(0.0);
      ss << "\n";
    }
  return ss.str();
}

}  // namespace dockbench::io
