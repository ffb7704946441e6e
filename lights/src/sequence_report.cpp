#include "dockbench/lights/sequence_report.h"

#include <algorithm>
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
  SequenceSummary s;
  s.frames = static_cast<int>(frames.size());
  std::vector<double> rms, jumps, turns, times;
  const SequenceFrame* previous = nullptr;
  for (const auto& f : frames) {
    ++s.statuses[FrameStatusName(f.status)];
    times.push_back(f.time_ms);
    if (f.cam_from_station) {
      ++s.with_pose;
      ++s.lights_used[f.lights];
      rms.push_back(f.rms_px);
      if (previous && previous->cam_from_station) {
        const Rigid3d& a = *previous->cam_from_station;
        const Rigid3d& b = *f.cam_from_station;
        jumps.push_back((a.Inverse().translation - b.Inverse().translation).norm());
        turns.push_back(RotationDistanceRad(a.rotation, b.rotation) * 180.0 / M_PI);
      }
    }
    previous = &f;
  }
  s.rms_median_px = Quantile(rms, 0.5);
  s.rms_p90_px = Quantile(rms, 0.9);
  s.jumps = static_cast<int>(jumps.size());
  s.jump_median_mm = Quantile(jumps, 0.5);
  s.jump_max_mm = jumps.empty() ? 0.0 : *std::max_element(jumps.begin(), jumps.end());
  s.turn_median_deg = Quantile(turns, 0.5);
  s.turn_max_deg = turns.empty() ? 0.0 : *std::max_element(turns.begin(), turns.end());
  s.time_median_ms = Quantile(times, 0.5);
  s.time_max_ms = times.empty() ? 0.0 : *std::max_element(times.begin(), times.end());
  return s;
}

bool FillSequenceReport(const std::string& dir, const std::string& title,
                        const std::vector<SequenceFrame>& frames, bool plots,
                        std::string* error) {
  const SequenceSummary s = SummariseSequence(frames);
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
  md << "Jumps: the camera's position in the station frame between consecutive frames "
        "that both have a pose "
        "("
     << s.jumps
     << " pairs); turns: the rotation between them. Time: detection and correspondence, "
        "decoding excluded, one run.\n\n";

  std::ostringstream csv;
  csv << "frame,name,status,tracking,lights,rms_px,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_"
         "deg,time_ms\n";
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k];
    csv << k << "," << fs::path(f.name).filename().string() << ","
        << FrameStatusName(f.status) << "," << TrackingStateName(f.tracking) << ","
        << f.lights << ",";
    if (f.cam_from_station) {
      const Eigen::Vector3d p = f.cam_from_station->Inverse().translation;
      const YawPitchRollDeg a = YawPitchRollFromRotation(f.cam_from_station->rotation);
      csv << Fixed(f.rms_px, 3) << "," << Fixed(p.x(), 1) << "," << Fixed(p.y(), 1) << ","
          << Fixed(p.z(), 1) << "," << Fixed(a.yaw_deg, 2) << "," << Fixed(a.pitch_deg, 2)
          << "," << Fixed(a.roll_deg, 2);
    } else {
      csv << ",,,,,,";
    }
    csv << "," << Fixed(f.time_ms, 2) << "\n";
  }
  const bool plot = plots && s.with_pose > 0 && io::ProgramOnPath("gnuplot");
  if (plot)
    md << "![pose track](track.png)\n\nCamera position in the station frame and the "
          "station's yaw, pitch and roll "
          "against frame number (gaps: no pose).\n";
  std::ofstream(fs::path(dir) / "report.md") << md.str();
  std::ofstream(fs::path(dir) / "track.csv") << csv.str();
  if (!plot) return true;
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,600 noenhanced\nset output 'track.png'\nset "
        "datafile separator ','\n"
     << "set multiplot layout 2,1\nset key outside right\nset grid\nset ylabel 'camera "
        "in station (mm)'\n"
     << "plot 'track.csv' every ::1 using 1:7 with linespoints pt 7 ps 0.5 title 'x', "
     << "'' every ::1 using 1:8 with linespoints pt 7 ps 0.5 title 'y', "
     << "'' every ::1 using 1:9 with linespoints pt 7 ps 0.5 title 'z'\n"
     << "set xlabel 'frame'\nset ylabel 'deg'\n"
     << "plot 'track.csv' every ::1 using 1:10 with linespoints pt 7 ps 0.5 title 'yaw', "
     << "'' every ::1 using 1:11 with linespoints pt 7 ps 0.5 title 'pitch', "
     << "'' every ::1 using 1:12 with linespoints pt 7 ps 0.5 title 'roll'\nunset "
        "multiplot\n";
  std::ofstream(fs::path(dir) / "track.gp") << gp.str();
  const bool ok = io::RunGnuplot("gnuplot", dir, "track.gp", error);
  fs::remove(fs::path(dir) / "track.gp");
  return ok;
}

}  // namespace dockbench::lights
