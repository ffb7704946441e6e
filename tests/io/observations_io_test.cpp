#include "dockbench/io/observations_io.h"

#include <gtest/gtest.h>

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

TEST(Observations, CsvRoundTrip) {
  std::vector<FrameObservation> frames = {{"f1", {3, 4}, {{1, 2}, {3.25, 4.5}}}};
  std::string error;
  const auto back = ParseObservationsCsv(ObservationsToCsv(frames), "mem", &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ((*back)[0].landmark_ids, frames[0].landmark_ids);
  EXPECT_EQ((*back)[0].pixels_px, frames[0].pixels_px);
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
