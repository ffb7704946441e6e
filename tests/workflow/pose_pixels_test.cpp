// Pose on labelled pixels (workflow/pose_pixels.h): the frame loop `dockbench
// pose --pixels` runs, with either solver, on exact projections of the
// paper's ring; each refusal names its option or the frame and id.
#include "dockbench/workflow/pose_pixels.h"

#include <gtest/gtest.h>

#include "dockbench/workflow/pixel_run.h"
#include "test_util.h"

namespace dockbench::workflow {
namespace {

struct Frames {
  CameraModel camera = testing::TestCamera();
  Layout layout = MakePaperStationLayout();
  Rigid3d truth = MakeCamFromStation({15, -20, 70}, {250, -150, 4500});
  std::vector<io::FrameObservation> frames;
  Frames() {
    // Frame "a": every light; frame "b": lights 5, 1, 2, 7 in that order.
    const auto pixels = *ProjectPoints(camera, layout.Positions(), truth);
    io::FrameObservation a{"a", {}, {}, std::nullopt};
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      a.landmark_ids.push_back(layout.landmarks[i].id);
      a.pixels_px.push_back(pixels[i]);
    }
    io::FrameObservation b{"b", {}, {}, std::nullopt};
    for (int i : {5, 1, 2, 7}) {
      b.landmark_ids.push_back(layout.landmarks[i].id);
      b.pixels_px.push_back(pixels[i]);
    }
    frames = {a, b};
  }
};

TEST(PosePixels, EachSolverPosesEveryFrameInOrderWithItsName) {
  const Frames f;
  for (const PoseSolver choice : {PoseSolver::kDockbench, PoseSolver::kOpenCvSqpnp}) {
    PoseOptions request;
    request.solver = choice;
    const PixelPoseOptions o = PixelPoseOptionsOf(request);
    const std::string solver = PoseSolverName(choice);
    std::string error;
    const auto records =
        PosePixelFrames(f.camera, f.layout, f.frames, o, "px.csv", "ring.yaml", &error);
    ASSERT_TRUE(records) << error;
    ASSERT_EQ(records->size(), 2u);
    EXPECT_EQ((*records)[0].frame, "a");
    EXPECT_EQ((*records)[1].frame, "b");
    EXPECT_EQ((*records)[1].ids, f.frames[1].landmark_ids);
    for (const auto& r : *records) {
      EXPECT_TRUE(r.ok) << solver << " " << r.frame << ": " << r.message;
      EXPECT_EQ(r.solver, solver == "dockbench" ? "dockbench-rpnp+refine" : solver);
      ASSERT_FALSE(r.candidates.empty());
      EXPECT_TRUE(
          testing::PoseNear(f.truth, r.candidates[0].cam_from_station, 1e-4, 1e-4))
          << solver << " " << r.frame;
    }
  }
}

TEST(PosePixels, RefusalsNameTheOptionOrTheFrameAndId) {
  Frames f;
  std::string error;
  PixelPoseOptions o;
  o.axis_pair_ids = {1};
  EXPECT_FALSE(
      PosePixelFrames(f.camera, f.layout, f.frames, o, "px.csv", "ring.yaml", &error));
  EXPECT_EQ(error.rfind("--axis-pair:", 0), 0u) << error;
  o.axis_pair_ids = {f.layout.landmarks[0].id, f.layout.landmarks[4].id};  // not in "b"
  EXPECT_FALSE(
      PosePixelFrames(f.camera, f.layout, f.frames, o, "px.csv", "ring.yaml", &error));
  EXPECT_NE(error.find("frame 'b'"), std::string::npos) << error;
  o = PixelPoseOptions{};
  o.estimator.pixel_sigma_px = -1.0;
  EXPECT_FALSE(
      PosePixelFrames(f.camera, f.layout, f.frames, o, "px.csv", "ring.yaml", &error));
  EXPECT_EQ(error.rfind("options:", 0), 0u) << error;
  f.frames[1].landmark_ids[2] = 99;
  EXPECT_FALSE(PosePixelFrames(f.camera, f.layout, f.frames, PixelPoseOptions{}, "px.csv",
                               "ring.yaml", &error));
  EXPECT_EQ(error, "px.csv: frame 'b': landmark id 99 is not in layout ring.yaml");
}

TEST(PosePixels, AnAxisPairIsUsedInEveryFrame) {
  Frames f;
  f.frames.resize(1);
  PixelPoseOptions o;
  o.axis_pair_ids = {f.layout.landmarks[2].id, f.layout.landmarks[6].id};
  std::string error;
  const auto records =
      PosePixelFrames(f.camera, f.layout, f.frames, o, "px.csv", "ring.yaml", &error);
  ASSERT_TRUE(records) << error;
  ASSERT_TRUE((*records)[0].ok);
  EXPECT_TRUE(testing::PoseNear(f.truth, (*records)[0].candidates[0].cam_from_station,
                                1e-4, 1e-4));
}

// The stream the command line writes (pixel_run.h): the CSV header with the
// filter's columns when it filters, a row per frame, and a frame that names
// an id the layout lacks stops it with the file's name.
TEST(PosePixelStream, WritesAHeaderAndARowAFrameAndStopsAtABadId) {
  Frames f;
  f.frames[0].time_s = 0.0;
  f.frames[1].time_s = 0.1;
  PoseOptions request;
  request.filter = true;
  request.pixel_sigma_px = 0.5;
  std::string error;
  auto poser = PixelPoser::Create(f.camera, f.layout, request, "px.csv", "ring.yaml",
                                  false, &error);
  ASSERT_TRUE(poser) << error;
  ASSERT_TRUE(poser->filter());
  std::size_t next = 0;
  const auto frames = [&](io::FrameObservation* frame, std::string*) {
    if (next == f.frames.size()) return false;
    *frame = f.frames[next++];
    return true;
  };
  std::string text;
  PixelStreamSettings settings;
  settings.format = PoseOutputFormat::kCsv;
  const auto run = PosePixelStream(
      *poser, frames, settings, [&](const std::string& t) { text += t; }, &error);
  ASSERT_TRUE(run) << error;
  EXPECT_EQ(run->frames, 2);
  std::vector<std::string> lines;
  for (std::size_t a = 0, b; (b = text.find('\n', a)) != std::string::npos; a = b + 1)
    lines.push_back(text.substr(a, b - a));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], io::PoseCsvColumns() + FilterCsvHeader());
  EXPECT_EQ(lines[1].rfind("a,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("b,", 0), 0u) << lines[2];

  f.frames[1].landmark_ids[0] = 99;
  next = 0;
  auto unfiltered = PixelPoser::Create(f.camera, f.layout, PoseOptions{}, "px.csv",
                                       "ring.yaml", false, &error);
  ASSERT_TRUE(unfiltered) << error;
  EXPECT_FALSE(PosePixelStream(
      *unfiltered, frames, PixelStreamSettings{}, [](const std::string&) {}, &error));
  EXPECT_NE(error.find("px.csv: frame 'b': landmark id 99 is not in layout ring.yaml"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace dockbench::workflow
