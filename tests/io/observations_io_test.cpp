#include "dockbench/io/observations_io.h"

#include <gtest/gtest.h>

#include <sstream>

namespace dockbench::io {
namespace {

TEST(Observations, CsvGroupsRowsByFrame) {
  std::string error;
  const auto f = ParseObservationsCsv(
      "# comment\nframe,id,u,v\na,0,1.5,2\na,1,3,4\nb,0,5,6\n", "obs.csv", &error);
  ASSERT_TRUE(f) << error;
  ASSERT_EQ(f->size(), 2u);
  EXPECT_EQ((*f)[0].frame_id, "a");
  EXPECT_EQ((*f)[0].landmark_ids, (std::vector<int>{0, 1}));
  EXPECT_EQ((*f)[0].pixels_px[0], Eigen::Vector2d(1.5, 2));
  EXPECT_EQ((*f)[1].pixels_px[0], Eigen::Vector2d(5, 6));
}

// The file is read as a stream: a frame's rows are consecutive, and a frame
// named again after another is refused at its line (grouping it would need
// the whole file in memory).
TEST(Observations, AFramesRowsAreTogetherAndAFrameNamedAgainIsRefused) {
  std::string error;
  EXPECT_FALSE(ParseObservationsCsv("frame,id,u,v\na,0,1,2\nb,0,3,4\na,1,5,6\n",
                                    "obs.csv", &error));
  EXPECT_EQ(error,
            "obs.csv:4: frame 'a' appears again after other frames (a frame's rows must "
            "be together)");
  // Many frames between: the finished frames' ids are kept compactly, not
  // forgotten.
  std::string csv = "frame,id,u,v\n";
  for (int i = 0; i < 20000; ++i) csv += "f" + std::to_string(i) + ",0,1,2\n";
  const auto many = ParseObservationsCsv(csv, "obs.csv", &error);
  ASSERT_TRUE(many) << error;
  EXPECT_EQ(many->size(), 20000u);
  EXPECT_FALSE(ParseObservationsCsv(csv + "f7,1,1,2\n", "obs.csv", &error));
  EXPECT_EQ(error.rfind("obs.csv:20002: frame 'f7' appears again", 0), 0u) << error;
  // JSON lines: consecutive lines of one frame are that frame's.
  const auto j = ParseObservationsJsonLines(
      "{\"frame\": \"a\", \"pixels\": {\"0\": [1, 2]}}\n"
      "{\"frame\": \"a\", \"pixels\": {\"1\": [3, 4]}}\n"
      "{\"frame\": \"b\", \"pixels\": {\"0\": [5, 6]}}\n",
      "obs.jsonl", &error);
  ASSERT_TRUE(j) << error;
  ASSERT_EQ(j->size(), 2u);
  EXPECT_EQ((*j)[0].landmark_ids, (std::vector<int>{0, 1}));
  EXPECT_FALSE(
      ParseObservationsJsonLines("{\"frame\": \"a\", \"pixels\": {\"0\": [1, 2]}}\n"
                                 "{\"frame\": \"b\", \"pixels\": {\"0\": [5, 6]}}\n"
                                 "{\"frame\": \"a\", \"pixels\": {\"1\": [3, 4]}}\n",
                                 "obs.jsonl", &error));
  EXPECT_EQ(error.rfind("obs.jsonl:3: frame 'a' appears again", 0), 0u) << error;
  // A stream hands the frames out one at a time, and says the end.
  ObservationStream stream(
      std::make_unique<std::istringstream>("frame,id,u,v\na,0,1,2\na,1,3,4\nb,0,5,6"),
      ObservationStream::Format::kCsv, "mem");
  FrameObservation f;
  ASSERT_TRUE(stream.Next(&f, &error)) << error;
  EXPECT_EQ(f.landmark_ids.size(), 2u);
  ASSERT_TRUE(stream.Next(&f, &error)) << error;
  EXPECT_EQ(f.frame_id, "b");
  EXPECT_EQ(f.pixels_px[0], Eigen::Vector2d(5, 6));  // the last row without a newline
  EXPECT_FALSE(stream.Next(&f, &error));
  EXPECT_EQ(error, "");
  EXPECT_EQ(stream.frames_read(), 2);
}

TEST(Observations, CsvRoundTrip) {
  std::vector<FrameObservation> frames = {
      {"f1", {3, 4}, {{1, 2}, {3.25, 4.5}}, std::nullopt}};
  std::string error;
  const auto back = ParseObservationsCsv(ObservationsToCsv(frames), "mem", &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ((*back)[0].landmark_ids, frames[0].landmark_ids);
  EXPECT_EQ((*back)[0].pixels_px, frames[0].pixels_px);
}

TEST(Observations, FramesMayGiveTheirTimesAllOrNone) {
  std::string error;
  auto csv = ParseObservationsCsv(
      "frame,id,u,v,time_s\na,0,1,2,0.5\na,1,3,4,0.5\nb,0,5,6,0.75\n", "t.csv", &error);
  ASSERT_TRUE(csv) << error;
  EXPECT_EQ((*csv)[0].time_s, 0.5);
  EXPECT_EQ((*csv)[1].time_s, 0.75);
  const auto back = ParseObservationsCsv(ObservationsToCsv(*csv), "mem", &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ((*back)[1].time_s, 0.75);
  EXPECT_FALSE(ParseObservationsCsv("frame,id,u,v,time_s\na,0,1,2,0.5\na,1,3,4,0.6\n",
                                    "t.csv", &error));
  EXPECT_NE(error.find("frame 'a' gives two times"), std::string::npos) << error;
  EXPECT_FALSE(
      ParseObservationsCsv("frame,id,u,v,time_s\na,0,1,2,inf\n", "t.csv", &error));
  EXPECT_NE(error.find("t.csv:2: column 'time_s': must be finite"), std::string::npos)
      << error;
  const auto json = ParseObservationsJsonLines(
      "{\"frame\": \"x\", \"time_s\": 1.5, \"pixels\": {\"0\": [1, 2]}}\n", "t.jsonl",
      &error);
  ASSERT_TRUE(json) << error;
  EXPECT_EQ((*json)[0].time_s, 1.5);
  EXPECT_FALSE(ParseObservationsJsonLines(
      "{\"frame\": \"x\", \"time_s\": 1.5, \"pixels\": {\"0\": [1, 2]}}\n"
      "{\"frame\": \"y\", \"pixels\": {\"0\": [1, 2]}}\n",
      "t.jsonl", &error));
  EXPECT_NE(error.find("t.jsonl:2: field 'time_s': missing"), std::string::npos) << error;
}

TEST(Observations, JsonLines) {
  std::string error;
  const auto f = ParseObservationsJsonLines(
      "{\"frame\": \"x\", \"pixels\": {\"0\": [1, 2], \"7\": [3, 4]}}\n\n{\"frame\": 12, "
      "\"pixels\": {\"1\": [5, 6]}}\n",
      "obs.jsonl", &error);
  ASSERT_TRUE(f) << error;
  ASSERT_EQ(f->size(), 2u);
  EXPECT_EQ((*f)[1].frame_id, "12");
  EXPECT_EQ((*f)[0].landmark_ids.size(), 2u);
}

TEST(Observations, BadCsvNamesLineAndColumn) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "empty file"},
      {"frame,id,u\n", "header must name"},
      {"frame,id,u,v\n", "no observation rows"},
      {"frame,id,u,v\na,0,1\n", ":2: expected 4 columns"},
      {"frame,id,u,v\na,x,1,2\n", ":2: column 'id'"},
      {"frame,id,u,v\na,0,1,zz\n", ":2: column 'v'"},
      {"frame,id,u,v\na,0,nan,1\n", "finite"},
      {"frame,id,u,v\na,0,1,1\na,0,2,2\n", ":3: landmark id 0 given twice"},
      {"frame,id,u,v\na,0,1e9,1\n", ":2: columns 'u', 'v': beyond 1e7 px"},
      {"frame,id,u,v\na,99999999999,1,1\n", ":2: column 'id'"},
      {"frame,id,u,v\n,0,1,1\n", ":2: column 'frame': empty"},
  };
  for (const auto& [text, expected] : cases) {
    std::string error;
    EXPECT_FALSE(ParseObservationsCsv(text, "obs.csv", &error)) << text;
    EXPECT_NE(error.find("obs.csv"), std::string::npos) << error;
    EXPECT_NE(error.find(expected), std::string::npos)
        << "'" << error << "' lacks '" << expected << "'";
  }
}

TEST(Observations, BadJsonNamesLineAndField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\"frame\": \"a\", \"pixels\": {\"0\": [1, 2]}\n", ":1: malformed JSON"},
      {"[1,2]\n", "expected a JSON object"},
      {"{\"pixels\": {}}\n", "'frame': missing"},
      {"{\"frame\": \"a\"}\n", "'pixels'"},
      {"{\"frame\": \"a\", \"pixels\": {\"q\": [1, 2]}}\n", "not an integer id"},
      {"{\"frame\": \"a\", \"pixels\": {\"0\": [1]}}\n", "'pixels.0': expected [u, v]"},
      {"\n", "no frames"},
  };
  for (const auto& [text, expected] : cases) {
    std::string error;
    EXPECT_FALSE(ParseObservationsJsonLines(text, "obs.jsonl", &error)) << text;
    EXPECT_NE(error.find(expected), std::string::npos)
        << "'" << error << "' lacks '" << expected << "'";
  }
}

}  // namespace
}  // namespace dockbench::io
