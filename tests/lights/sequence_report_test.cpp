// The sequence report's figures on a made-up track with known jumps.
#include "dockbench/lights/sequence_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "dockbench/lights/sequence_log.h"
#include "dockbench/pose/synthetic.h"

namespace dockbench::lights {
namespace {

std::vector<SequenceFrame> Track() {
  std::vector<SequenceFrame> frames;
  for (int k = 0; k < 6; ++k) {
    SequenceFrame f;
    f.name = "clip/frame_" + std::to_string(k) + ".jpg";
    f.status = k == 3 ? FrameStatus::kNoConsistentAssignment : FrameStatus::kOk;
    f.time_ms = 1.0 + k;
    if (k != 3) {
      // The camera 10 mm further along x and 1 deg more yaw each frame.
      const Rigid3d station_from_cam{
          RotationFromAngleAxis(Eigen::Vector3d(0, 0, k * M_PI / 180.0)),
          Eigen::Vector3d(10.0 * k, 0, -5000)};
      f.cam_from_station = station_from_cam.Inverse();
      f.lights = k < 3 ? 8 : 5;
      f.rms_px = 0.5 * (k + 1);
    }
    frames.push_back(f);
  }
  return frames;
}

TEST(SequenceReport, CountsJumpsAndTurnsBetweenConsecutivePosedFrames) {
  const SequenceSummary s = SummariseSequence(Track());
  EXPECT_EQ(s.frames, 6);
  EXPECT_EQ(s.with_pose, 5);
  EXPECT_EQ(s.statuses.at("ok"), 5);
  EXPECT_EQ(s.statuses.at("no_consistent_assignment"), 1);
  EXPECT_EQ(s.lights_used.at(8), 3);
  EXPECT_EQ(s.lights_used.at(5), 2);
  // Pairs (0,1), (1,2), (4,5): the gap at frame 3 breaks the chain.
  EXPECT_EQ(s.jumps, 3);
  EXPECT_NEAR(s.jump_median_mm, 10.0, 1e-9);
  EXPECT_NEAR(s.jump_max_mm, 10.0, 1e-9);
  EXPECT_NEAR(s.turn_max_deg, 1.0, 1e-9);
  EXPECT_NEAR(s.rms_median_px, 1.5, 1e-12);  // of 0.5, 1.0, 1.5, 2.5, 3.0
  EXPECT_NEAR(s.time_max_ms, 6.0, 1e-12);
}

TEST(SequenceReport, WritesTheTableAndTheTrack) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("dockbench-seq-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string error;
  ASSERT_TRUE(FillSequenceReport(dir.string(), "clip", Track(), false, &error)) << error;
  std::ifstream csv(dir / "track.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(header.rfind("frame,name,status", 0), 0u);
  EXPECT_EQ(first.rfind("0,frame_0.jpg,ok,", 0), 0u) << first;
  std::ifstream md(dir / "report.md");
  const std::string text((std::istreambuf_iterator<char>(md)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| 6 | 5 | no_consistent_assignment 1, ok 5 | 5: 2, 8: 3 |"),
            std::string::npos)
      << text;
  EXPECT_FALSE(std::filesystem::exists(dir / "track.png"));
  std::filesystem::remove_all(dir);
}

// track.csv's first column is the frame's number from its name (a clip of
// footage starts at 6201, a folder may skip frames), its index when names
// carry none; the position columns say which frame they are in.
TEST(SequenceReport, TheTrackIsByFrameNumberWithItsFramesNamed) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("dockbench-seq-n-" + std::to_string(::getpid()));
  auto first_column = [&](std::vector<SequenceFrame> frames) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::string error;
    EXPECT_TRUE(FillSequenceReport(dir.string(), "clip", frames, false, &error)) << error;
    std::ifstream csv(dir / "track.csv");
    std::string line, header;
    std::getline(csv, header);
    EXPECT_NE(header.find(",camera_position_in_station_x_mm,"), std::string::npos)
        << header;
    std::vector<std::string> firsts;
    while (std::getline(csv, line)) firsts.push_back(line.substr(0, line.find(',')));
    return firsts;
  };
  std::vector<SequenceFrame> frames = Track();
  const std::vector<int> numbers = {6201, 6202, 6205, 6206, 6210, 6211};
  for (std::size_t k = 0; k < frames.size(); ++k)
    frames[k].name = "clip/frame_" + std::to_string(numbers[k]) + ".jpg";
  EXPECT_EQ(first_column(frames),
            (std::vector<std::string>{"6201", "6202", "6205", "6206", "6210", "6211"}));
  frames[4].name = "clip/frame_6203.jpg";  // not increasing: the index instead
  EXPECT_EQ(first_column(frames),
            (std::vector<std::string>{"0", "1", "2", "3", "4", "5"}));
  frames[4].name = "clip/still.jpg";  // no number
  EXPECT_EQ(first_column(frames).back(), "5");
  std::filesystem::remove_all(dir);
}

// The frames kept in a temporary file as a run makes them (any clip length)
// give the same report as the frames in memory, byte for byte, and the file
// goes with the log.
// A filter's states through the gap the per-frame track has, 5 mm and half a
// degree a frame, with NIS 2 per frame of 4 dof.
std::vector<SequenceFrame> FilteredTrack() {
  std::vector<SequenceFrame> frames = Track();
  for (int k = 0; k < 6; ++k) {
    SequenceFrame& f = frames[k];
    f.filter = true;
    const Rigid3d station_from_cam{
        RotationFromAngleAxis(Eigen::Vector3d(0, 0, 0.5 * k * M_PI / 180.0)),
        Eigen::Vector3d(5.0 * k, 0, -5000)};
    f.filtered_cam_from_station = station_from_cam.Inverse();
    if (k > 0) {
      f.nis = 2.0;
      f.nis_dof = 4;
    }
  }
  return frames;
}

TEST(SequenceReport, AFiltersTrackHasItsOwnFiguresColumnsAndNis) {
  const SequenceSummary s = SummariseSequence(FilteredTrack());
  EXPECT_TRUE(s.filter);
  EXPECT_EQ(s.filtered, 6);
  EXPECT_EQ(s.filtered_jumps, 5);  // no gap: the filter had a state in frame 3
  EXPECT_NEAR(s.filtered_jump_median_mm, 5.0, 1e-9);
  EXPECT_NEAR(s.filtered_turn_max_deg, 0.5, 1e-9);
  EXPECT_EQ(s.updates, 5);
  EXPECT_NEAR(s.nis_per_dof, 0.5, 1e-12);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("dockbench-seqfilter-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string error;
  ASSERT_TRUE(FillSequenceReport(dir.string(), "clip", FilteredTrack(), false, &error));
  std::ifstream csv(dir / "track.csv");
  std::string header, first, second;
  std::getline(csv, header);
  std::getline(csv, first);
  std::getline(csv, second);
  EXPECT_NE(header.find(",filtered_camera_position_in_station_x_mm,"), std::string::npos);
  EXPECT_EQ(header.substr(header.size() - 12), ",nis,nis_dof");
  auto fields = [](const std::string& line) {
    return std::count(line.begin(), line.end(), ',');
  };
  EXPECT_EQ(fields(first), fields(header));
  EXPECT_EQ(second.substr(second.size() - 8), ",2.000,4");
  std::ifstream md(dir / "report.md");
  const std::string report(std::istreambuf_iterator<char>(md), {});
  EXPECT_NE(report.find("| 6 | 5.0 / 5.0 | 0.50 / 0.50 | 5 | 0.50 |"), std::string::npos)
      << report;
  // A log gives the same report: the filter's fields go through its file.
  SequenceLog log;
  ASSERT_TRUE(log.Open(&error)) << error;
  for (const auto& f : FilteredTrack()) ASSERT_TRUE(log.Add(f));
  std::vector<SequenceFrame> back;
  ASSERT_TRUE(log.ForEach([&](const SequenceFrame& f) { back.push_back(f); }, &error));
  const SequenceSummary from_log = SummariseSequence(back);
  EXPECT_EQ(from_log.filtered, 6);
  EXPECT_EQ(from_log.updates, 5);
  EXPECT_EQ(from_log.filtered_jump_median_mm, s.filtered_jump_median_mm);
  std::filesystem::remove_all(dir);
}

TEST(SequenceLog, GivesTheReportOfTheFramesInMemory) {
  std::vector<SequenceFrame> frames = Track();
  frames[1].name = "odd, name\nwith a newline.jpg";
  const auto dir = std::filesystem::temp_directory_path() /
                   ("dockbench-seqlog-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "memory");
  std::filesystem::create_directories(dir / "log");
  std::string error;
  ASSERT_TRUE(
      FillSequenceReport((dir / "memory").string(), "clip", frames, false, &error));
  {
    SequenceLog log;
    ASSERT_TRUE(log.Open(&error)) << error;
    for (const auto& f : frames) ASSERT_TRUE(log.Add(f));
    EXPECT_EQ(log.frames(), 6);
    std::vector<SequenceFrame> back;
    ASSERT_TRUE(log.ForEach([&](const SequenceFrame& f) { back.push_back(f); }, &error));
    ASSERT_EQ(back.size(), frames.size());
    for (std::size_t k = 0; k < frames.size(); ++k) {
      EXPECT_EQ(back[k].name, frames[k].name);
      EXPECT_EQ(back[k].status, frames[k].status);
      EXPECT_EQ(back[k].cam_from_station.has_value(),
                frames[k].cam_from_station.has_value());
      if (frames[k].cam_from_station) {
        EXPECT_EQ(back[k].cam_from_station->translation,
                  frames[k].cam_from_station->translation);
        EXPECT_EQ(back[k].cam_from_station->rotation,
                  frames[k].cam_from_station->rotation);
      }
    }
    const SequenceSource source = [&log](const auto& visit, std::string* why) {
      return log.ForEach(visit, why);
    };
    ASSERT_TRUE(FillSequenceReport((dir / "log").string(), "clip", source, false, &error))
        << error;
    // Frames added after a read-back follow the earlier ones.
    ASSERT_TRUE(log.Add(frames[0]));
    int n = 0;
    ASSERT_TRUE(log.ForEach([&](const SequenceFrame&) { ++n; }, &error));
    EXPECT_EQ(n, 7);
  }
  for (const char* file : {"report.md", "track.csv"}) {
    std::ifstream a(dir / "memory" / file), b(dir / "log" / file);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}),
              std::string(std::istreambuf_iterator<char>(b), {}))
        << file;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dockbench::lights
