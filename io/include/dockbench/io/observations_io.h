// Landmark pixels per frame, as `dockbench pose` reads them.
//
// CSV (long format, one landmark per row, header required, '#' comments):
//   frame,id,u,v
//   f0001,0,812.4,455.1
// JSON lines (one frame per line):
//   {"frame": "f0001", "pixels": {"0": [812.4, 455.1], "1": [...]}}
// A frame may list any subset of the layout's landmarks.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace dockbench::io {

struct FrameObservation {
  std::string frame_id;
  std::vector<int> landmark_ids;
  std::vector<Eigen::Vector2d> pixels_px;
};

// Format by extension: .csv, or .jsonl / .ndjson / .json (JSON lines).
std::optional<std::vector<FrameObservation>> ReadObservationsFile(const std::string& path,
                                                                  std::string* error);
std::optional<std::vector<FrameObservation>> ParseObservationsCsv(
    const std::string& text, const std::string& source, std::string* error);
std::optional<std::vector<FrameObservation>> ParseObservationsJsonLines(
    const std::string& text, const std::string& source, std::string* error);

std::string ObservationsToCsv(const std::vector<FrameObservation>& frames);

}  // namespace dockbench::io
