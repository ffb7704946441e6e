#include "dockbench/lights/sequence_report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dockbench/io/file_util.h"
#include "dockbench/io/report_format.h"
#include "dockbench/pose/euler.h"

namespace dockbench::lights {
namespace {

namespace fs = std::filesystem;

using io::report_format::Fixed;

// The q-quantile (nearest rank) of v, 0 when empty.
double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k =
      static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * v.size())));
  return v[k];
}

// Each frame's number: the integer that ends every name's stem when they all
// have one and it increases (frame_6201.jpg -> 6201, a video's frame
// numbers), else its index in the sequence. Fed a name at a time: 8 bytes
// a frame while the names have numbers, none once one has not.
class FrameNumbers {
 public:
  void Add(const std::string& name) {
    ++count_;
    if (!numbered_) return;
    const std::string stem = fs::path(name).stem().string();
    std::size_t start = stem.size();
    while (start > 0 && std::isdigit(static_cast<unsigned char>(stem[start - 1])))
      --start;
    if (start == stem.size() || stem.size() - start > 15) return Drop();
    const long n = std::stol(stem.substr(start));
    if (!numbers_.empty() && n <= numbers_.back()) return Drop();
    numbers_.push_back(n);
  }
  long operator[](std::size_t k) const { return numbered_ ? numbers_[k] : long(k); }

 private:
  void Drop() {
    numbered_ = false;
    numbers_.clear();
    numbers_.shrink_to_fit();
  }
  std::vector<long> numbers_;
  bool numbered_ = true;
  std::size_t count_ = 0;
};

// Consecutive poses' jumps (the camera's position in the station frame, mm)
// and turns (deg), a pose at a time; nullopt breaks the chain.
class Steps {
 public:
  void Add(const std::optional<Rigid3d>& pose) {
    if (pose && previous_) {
      jumps.push_back(
          (previous_->Inverse().translation - pose->Inverse().translation).norm());
      turns.push_back(RotationDistanceRad(previous_->rotation, pose->rotation) * 180.0 /
                      M_PI);
    }
    previous_ = pose;
  }
  std::vector<double> jumps, turns;

 private:
  std::optional<Rigid3d> previous_;
};

double MaxOf(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

// The summary, a frame at a time: the quantiles need each figure's values
// (8 bytes a frame each), nothing else is kept.
class SummaryBuilder {
 public:
  void Add(const SequenceFrame& f) {
    ++s_.frames;
    if (f.filter) {
      s_.filter = true;
      s_.filtered += f.filtered_cam_from_station.has_value();
      filtered_.Add(f.filtered_cam_from_station);
      if (f.nis_dof > 0) {
        ++s_.updates;
        nis_ += f.nis;
        nis_dof_ += f.nis_dof;
      }
    }
    ++s_.statuses[FrameStatusName(f.status)];
    times_.push_back(f.time_ms);
    if (f.cam_from_station) {
      ++s_.with_pose;
      ++s_.lights_used[f.lights];
      rms_.push_back(f.rms_px);
    }
    per_frame_.Add(f.cam_from_station);
  }
  SequenceSummary Finish() {
    s_.rms_median_px = Quantile(rms_, 0.5);
    s_.rms_p90_px = Quantile(rms_, 0.9);
    s_.jumps = static_cast<int>(per_frame_.jumps.size());
    s_.jump_median_mm = Quantile(per_frame_.jumps, 0.5);
    s_.jump_max_mm = MaxOf(per_frame_.jumps);
    s_.turn_median_deg = Quantile(per_frame_.turns, 0.5);
    s_.turn_max_deg = MaxOf(per_frame_.turns);
    s_.time_median_ms = Quantile(times_, 0.5);
    s_.time_max_ms = MaxOf(times_);
    s_.filtered_jumps = static_cast<int>(filtered_.jumps.size());
    s_.filtered_jump_median_mm = Quantile(filtered_.jumps, 0.5);
    s_.filtered_jump_max_mm = MaxOf(filtered_.jumps);
    s_.filtered_turn_median_deg = Quantile(filtered_.turns, 0.5);
    s_.filtered_turn_max_deg = MaxOf(filtered_.turns);
    s_.nis_per_dof = nis_dof_ > 0 ? nis_ / nis_dof_ : 0.0;
    return s_;
  }

 private:
  SequenceSummary s_;
  std::vector<double> rms_, times_;
  Steps per_frame_, filtered_;
  double nis_ = 0.0;
  long long nis_dof_ = 0;
};

// track.png: the camera's position and the station's angles against frame
// number, lines broken where a frame has no pose, ambiguous frames ringed.
// It plots track.plot.csv, track.csv with NaN for the empty fields (gnuplot
// joins a line across a record it skips, and breaks it at a NaN).
// With a filter, its track as lines over the per-frame points (TrackRow's
// columns 14 on) and a third panel of its NIS per dof.
std::string TrackPlotScript(bool filter) {
  // Each quantity's points and its filtered line in one colour (lc `colour`).
  auto series = [filter](int column, int colour, const char* title) {
    std::ostringstream s;
    s << "'track.plot.csv' every ::1 using 1:" << column
      << (filter ? " with points" : " with linespoints") << " pt 7 ps 0.5 lc " << colour
      << " title '" << title << "', "
      << "'' every ::1 using 1:(strcol(3) eq 'ambiguous' ? $" << column
      << " : 1/0) with points pt 6 ps 1.4 lc rgb 'black' notitle";
    if (filter)
      s << ", '' every ::1 using 1:" << column + 7 << " with lines lw 2 lc " << colour
        << " title '" << title << " filtered'";
    return s.str();
  };
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900," << (filter ? 860 : 600)
     << " noenhanced\nset output 'track.png'\n"
     << "set datafile separator ','\nset multiplot layout " << (filter ? 3 : 2)
     << ",1 title 'gaps: no pose; rings: ambiguous"
     << (filter ? "; points: per frame, lines: filtered" : "")
     << "'\nset key outside right\nset grid\n"
     << "set ylabel 'camera in station (mm)'\nplot " << series(7, 1, "x") << ", "
     << series(8, 2, "y") << ", " << series(9, 3, "z") << "\n"
     << (filter ? "" : "set xlabel 'frame'\n")
     << "set ylabel 'R_cam_station (deg)'\nplot " << series(10, 1, "yaw") << ", "
     << series(11, 2, "pitch") << ", " << series(12, 3, "roll") << "\n";
  if (filter)
    gp << "set xlabel 'frame'\nset ylabel 'NIS / dof'\nset yrange [0:*]\n"
          "set offsets graph 0, graph 0, graph 0.15, graph 0\n"
          "plot 'track.plot.csv' every ::1 using 1:($20 / $21) with linespoints pt 7 ps "
          "0.5 "
          "lc 4 title 'NIS / dof', 1 with lines dt 2 lc rgb 'black' title 'consistent'\n";
  gp << "unset multiplot\n";
  return gp.str();
}

}  // namespace

SequenceFrame SequenceFrameFrom(const std::string& name, const FrameResult& f) {
  SequenceFrame s;
  s.name = name;
  s.status = f.status;
  s.tracking = f.tracking;
  s.time_ms = f.detect_ms + f.match_ms;
  if (f.has_pose() && !f.match.estimate.candidates.empty()) {
    s.cam_from_station = f.match.estimate.candidates.front().cam_from_station;
    s.rms_px = f.match.estimate.candidates.front().rms_px;
    s.lights = f.match.best.matched;
  }
  return s;
}

SequenceSummary SummariseSequence(const std::vector<SequenceFrame>& frames) {
  SummaryBuilder summary;
  for (const auto& f : frames) summary.Add(f);
  return summary.Finish();
}

namespace {

// The camera's position in the station and yaw, pitch, roll of a pose, six
// fields; empty ones without.
std::string PoseFields(const std::optional<Rigid3d>& pose) {
  if (!pose) return ",,,,,";
  std::ostringstream csv;
  const Eigen::Vector3d p = pose->Inverse().translation;
  const YawPitchRollDeg a = YawPitchRollFromRotation(pose->rotation);
  csv << Fixed(p.x(), 1) << "," << Fixed(p.y(), 1) << "," << Fixed(p.z(), 1) << ","
      << Fixed(a.yaw_deg, 2) << "," << Fixed(a.pitch_deg, 2) << ","
      << Fixed(a.roll_deg, 2);
  return csv.str();
}

// One track.csv row; with a filter its pose's fields (columns 14-19, from 1)
// and the NIS with its dof (20-21).
std::string TrackRow(long number, const SequenceFrame& f, bool filter) {
  std::ostringstream csv;
  csv << number << "," << fs::path(f.name).filename().string() << ","
      << FrameStatusName(f.status) << "," << TrackingStateName(f.tracking) << ","
      << f.lights << ",";
  csv << (f.cam_from_station ? Fixed(f.rms_px, 3) : std::string()) << ","
      << PoseFields(f.cam_from_station) << "," << Fixed(f.time_ms, 2);
  if (filter) {
    csv << "," << PoseFields(f.filtered_cam_from_station) << ",";
    if (f.nis_dof > 0)
      csv << Fixed(f.nis, 3) << "," << f.nis_dof;
    else
      csv << ",";
  }
  csv << "\n";
  return csv.str();
}

// The row as gnuplot reads it: the empty fields of a frame without a pose
// as NaN (gnuplot joins a line across a record it skips, and breaks it at a
// NaN).
std::string PlotRow(const std::string& row) {
  std::string out;
  for (std::size_t k = 0; k < row.size(); ++k) {
    out += row[k];
    if (row[k] == ',' && (k + 1 == row.size() || row[k + 1] == ',')) out += "NaN";
  }
  return out;
}

std::string ReportMarkdown(const std::string& title, const SequenceSummary& s,
                           bool plot) {
  std::ostringstream md;
  md << "# " << title << "\n\n";
  md << "No pose ground truth: judge the track's smoothness, the residuals and the "
        "identities.\n\n";
  md << "| frames | with a pose | statuses | lights used (lights: frames) | RMS median / "
        "p90 (px) | "
        "jump median / max (mm) | turn median / max (deg) | time median / max (ms) |\n";
  md << "|---|---|---|---|---|---|---|---|\n";
  md << "| " << s.frames << " | " << s.with_pose << " | ";
  bool first = true;
  for (const auto& [status, n] : s.statuses)
    md << (first ? "" : ", ") << status << " " << n, first = false;
  md << " | ";
  first = true;
  for (const auto& [lights, n] : s.lights_used)
    md << (first ? "" : ", ") << lights << ": " << n, first = false;
  md << " | " << Fixed(s.rms_median_px, 2) << " / " << Fixed(s.rms_p90_px, 2) << " | "
     << Fixed(s.jump_median_mm, 1) << " / " << Fixed(s.jump_max_mm, 1) << " | "
     << Fixed(s.turn_median_deg, 2) << " / " << Fixed(s.turn_max_deg, 2) << " | "
     << Fixed(s.time_median_ms, 2) << " / " << Fixed(s.time_max_ms, 2) << " |\n\n";
  if (s.filter) {
    md << "The filter (pose --filter, docs/tracking.md):\n\n"
          "| frames with a state | jump median / max (mm) | turn median / max (deg) | "
          "updates | NIS / dof |\n|---|---|---|---|---|\n";
    md << "| " << s.filtered << " | " << Fixed(s.filtered_jump_median_mm, 1) << " / "
       << Fixed(s.filtered_jump_max_mm, 1) << " | "
       << Fixed(s.filtered_turn_median_deg, 2) << " / "
       << Fixed(s.filtered_turn_max_deg, 2) << " | " << s.updates << " | "
       << Fixed(s.nis_per_dof, 2) << " |\n\n";
    md << "NIS / dof: the normalised innovations summed over the updates over their "
          "summed degrees of freedom; 1 when the stated uncertainty is right, below 1 "
          "when it is larger than the frame-to-frame scatter.\n\n";
  }
  md << "Jumps: the camera's position in the station frame between consecutive frames "
        "that both have a pose "
        "("
     << s.jumps
     << " pairs); turns: the rotation between them. Time: detection and correspondence, "
        "decoding excluded, one run.\n\n";
  md << "track.csv: `frame` is the number the frame's name ends in (its index when "
        "the names have none); camera_position_in_station_*_mm is the JSON's "
        "camera_position_in_station_mm (the camera in the station frame), yaw/pitch/roll "
        "the JSON's yaw_pitch_roll_deg (of R_cam_station, the paper's convention); empty "
        "where a frame has no pose.\n\n";
  if (plot)
    md << "![pose track](track.png)\n\nCamera position in the station frame and the "
          "station's yaw, pitch and roll "
          "against frame number (gaps: no pose; rings: ambiguous frames).\n";
  return md.str();
}

}  // namespace

bool FillSequenceReport(const std::string& dir, const std::string& title,
                        const SequenceSource& frames, bool plots, std::string* error) {
  // Two passes over the frames: the numbering and the summary, then the rows.
  FrameNumbers numbers;
  SummaryBuilder summary;
  if (!frames(
          [&](const SequenceFrame& f) {
            numbers.Add(f.name);
            summary.Add(f);
          },
          error))
    return false;
  const SequenceSummary s = summary.Finish();
  const bool plot = plots && s.with_pose > 0 && io::ProgramOnPath("gnuplot");
  std::ofstream(fs::path(dir) / "report.md") << ReportMarkdown(title, s, plot);
  const std::string header =
      std::string(
          "frame,name,status,tracking,lights,rms_px,camera_position_in_station_x_mm,"
          "camera_position_in_station_y_mm,camera_position_in_station_z_mm,yaw_deg,"
          "pitch_deg,roll_deg,time_ms") +
      (s.filter ? ",filtered_camera_position_in_station_x_mm,"
                  "filtered_camera_position_in_station_y_mm,"
                  "filtered_camera_position_in_station_z_mm,filtered_yaw_deg,"
                  "filtered_pitch_deg,filtered_roll_deg,nis,nis_dof"
                : "") +
      "\n";
  std::ofstream csv(fs::path(dir) / "track.csv");
  std::ofstream plot_csv;
  if (plot) plot_csv.open(fs::path(dir) / "track.plot.csv");
  csv << header;
  if (plot) plot_csv << header;
  std::size_t k = 0;
  if (!frames(
          [&](const SequenceFrame& f) {
            const std::string row = TrackRow(numbers[k++], f, s.filter);
            csv << row;
            if (plot) plot_csv << PlotRow(row);
          },
          error))
    return false;
  csv.close();
  if (!plot) return true;
  plot_csv.close();
  std::ofstream(fs::path(dir) / "track.gp") << TrackPlotScript(s.filter);
  const bool ok = io::RunGnuplot("gnuplot", dir, "track.gp", error);
  fs::remove(fs::path(dir) / "track.gp");
  fs::remove(fs::path(dir) / "track.plot.csv");
  return ok;
}

bool FillSequenceReport(const std::string& dir, const std::string& title,
                        const std::vector<SequenceFrame>& frames, bool plots,
                        std::string* error) {
  return FillSequenceReport(
      dir, title,
      [&frames](const std::function<void(const SequenceFrame&)>& visit, std::string*) {
        for (const auto& f : frames) visit(f);
        return true;
      },
      plots, error);
}

}  // namespace dockbench::lights
