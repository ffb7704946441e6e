// The sequence report's figures on a made-up track with known jumps.
#include "dockbench/lights/sequence_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace dockbench::lights
