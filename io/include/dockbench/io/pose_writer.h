// What `dockbench pose` prints for a frame, whichever solver produced the
// pose (RPnP + refinement, an OpenCV solver, the lights pipeline): one JSON
// object per line, or one CSV row. The record holds the solver's candidate
// list as it is (PoseCandidateResult, best first), so no caller copies
// candidates into parallel arrays.
#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dockbench/pose/covariance.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/pose/outcome.h"
#include "dockbench/pose/rigid3.h"
#include "dockbench/pose/status.h"

namespace dockbench::io {

struct PoseRecord {
  std::string frame;
  std::string status = "no_solution";  // the status name printed
  // The status in the shared vocabulary (pose/outcome.h), for a caller that
  // acts on it rather than prints it.
  Outcome outcome = Outcome::kNoResult;
  // Pose fields are printed when true; an inconsistent fit with candidates
  // prints them too (see PoseRecordJson).
  bool ok = false;
  bool inconsistent_fit = false;
  std::string solver, message;
  std::vector<int> ids;  // landmark ids of the pixels used, in their order
  // Best first; residuals are printed when the best has them.
  std::vector<PoseCandidateResult> candidates;
  bool has_cost = true;  // false: the solver defines no cost (OpenCV's)
  std::optional<PoseCovariance> covariance;  // printed when ok
  double second_to_best_cost_ratio = std::numeric_limits<double>::quiet_NaN();
  // Print the best candidate's iterations and termination (the pixel-mode
  // refinement's; the lights pipeline does not report them).
  bool print_termination = false;
};

// From EstimatePose's result for one frame.
PoseRecord PoseRecordFromEstimate(const std::string& frame, const std::vector<int>& ids,
                                  const std::string& solver,
                                  const PoseEstimate& estimate);
// The record every solver's starts from (OpenCV's: peer/opencv_pnp.h).
PoseRecord PoseRecordOf(const std::string& frame, const std::vector<int>& ids,
                        const std::string& solver, PoseStatus status,
                        const std::string& message);

// The pose of a candidate as reported: t_cam_station_mm, yaw/pitch/roll,
// R_cam_station and the camera's position in the station frame.
nlohmann::json PoseJson(const Rigid3d& cam_from_station);
// One frame as a JSON object; all_candidates lists every candidate.
nlohmann::json PoseRecordJson(const PoseRecord& record, bool all_candidates);

// The CSV header line (with its newline) and a row without its newline; the
// status column prints record.status. Non-finite numbers are empty fields.
// PoseCsvColumns: the header's names without the newline, for a writer that
// adds its own columns after them.
std::string PoseCsvHeader();
std::string PoseCsvColumns();
std::string PoseCsvRow(const PoseRecord& record);
// A CSV field, quoted when it holds a comma, quote or newline.
std::string CsvQuote(const std::string& field);

}  // namespace dockbench::io
