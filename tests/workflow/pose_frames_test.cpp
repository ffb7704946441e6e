// Pose from frames as a library call (pose_frames.h): the options, the frame
// loop and its writers, on rendered frames with known truth.
#include "dockbench/workflow/pose_frames.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "dockbench/pose/synthetic.h"
#include "dockbench/render/render.h"
#include "dockbench/workflow/pose_run.h"
#include "fixtures.h"

namespace dockbench::workflow {
namespace {

using test_fixtures::FixtureCamera;
using test_fixtures::FixtureLayout;

Rigid3d Approach(double range_mm) {
  return MakeCamFromStation({6.0, -4.0, 20.0}, {120.0, -80.0, range_mm});
}

// A reader over rendered frames at the given ranges; a range of 0 is a frame
// that cannot be decoded.
io::FrameReader RenderedFrames(const Layout& layout,
                               const std::vector<double>& ranges_mm) {
  auto index = std::make_shared<std::size_t>(0);
  return [=](std::string* name, cv::Mat* image, std::string* error) {
    if (*index >= ranges_mm.size()) return false;
    const double range = ranges_mm[(*index)++];
    *name = "frame" + std::to_string(*index);
    error->clear();
    if (range == 0.0) {
      *image = cv::Mat();
      *error = *name + ": cannot read as an image";
      return true;
    }
    *image = render::RenderStation(FixtureCamera(), layout, Approach(range),
                                   render::RenderOptions{})
                 .image;
    return true;
  };
}

std::size_t CsvFields(const std::string& line) {
  return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
}

TEST(PoseFrames, EachBadOptionIsRefusedByItsName) {
  const CameraModel camera = FixtureCamera();
  const Layout layout = FixtureLayout("ring8_distinguished");
  const auto refused = [&](PoseOptions o) {
    std::string error;
    EXPECT_FALSE(FramePoser::Create(camera, layout, o, &error));
    return error;
  };
  PoseOptions o;
  o.roi = {1200, 0, 200, 100};
  EXPECT_EQ(refused(o), "--roi: 200x100+1200+0 is not inside the 1280x960 image");
  o.roi = {0, 0, 10};
  EXPECT_EQ(refused(o), "--roi: expected X,Y,WIDTH,HEIGHT");
  o = {};
  o.colour_key = lights::ColourKeyChoice::kLayout;  // the ring's lights have no colour
  EXPECT_EQ(refused(o).rfind("--colour-key: ", 0), 0u);
  o = {};
  o.threshold_percent = -5.0;
  EXPECT_FALSE(refused(o).empty());
  o = {};
  o.centroid_sigma_px = -1.0;
  EXPECT_FALSE(refused(o).empty());
}

// The mapping the pose command and the layout fit share: each option lands
// in its pipeline field, and a bad one is refused by its name there too.
TEST(PoseFrames, PipelineOptionsOfMapsEachOptionAndRefusesBadOnesByName) {
  const CameraModel camera = FixtureCamera();
  const Layout layout = FixtureLayout("ring8_distinguished");
  PoseOptions o;
  o.channel = lights::ChannelMode::kBlue;
  o.threshold_window_px = 120;
  o.threshold_percent = 25.0;
  o.merge = lights::MergeMethod::kNone;
  o.roi = {10, 20, 300, 200};
  o.centroid_sigma_px = 0.3;
  o.centroid_sigma_floor_px = 0.4;
  o.shot_noise = 0.01;
  o.given.insert("--centroid-sigma-floor");
  o.layout_sigma_mm = 15.0;
  o.attitude_prior = AttitudePrior{2.0, -3.0, 10.0};
  o.track = true;
  o.max_unseen_per_seen = 0.5;
  std::string error;
  const auto p = PipelineOptionsOf(camera, layout, o, &error);
  ASSERT_TRUE(p) << error;
  EXPECT_EQ(p->detector.channel.mode, lights::ChannelMode::kBlue);
  EXPECT_EQ(p->detector.threshold.window_px, 120);
  EXPECT_EQ(p->detector.threshold.percent, 25.0);
  EXPECT_EQ(p->detector.merge, lights::MergeMethod::kNone);
  EXPECT_EQ(p->detector.roi, cv::Rect(10, 20, 300, 200));
  EXPECT_EQ(p->match.centroid_sigma_px, 0.3);
  EXPECT_EQ(p->detector.centroid_sigma_floor_px, 0.4);
  EXPECT_EQ(p->match.sigma_floor_px, 0.4);
  EXPECT_EQ(p->detector.shot_noise, 0.01);
  EXPECT_EQ(p->match.layout_sigma_mm, 15.0);
  ASSERT_TRUE(p->match.attitude_prior);
  EXPECT_EQ(p->match.attitude_prior->roll_deg, -3.0);
  EXPECT_TRUE(p->track);
  EXPECT_EQ(p->max_unseen_per_seen, 0.5);
  o = {};
  o.roi = {0, 0, 0, 10};
  EXPECT_FALSE(PipelineOptionsOf(camera, layout, o, &error));
  EXPECT_EQ(error.rfind("--roi: ", 0), 0u) << error;
}

TEST(PoseFrames, TheLoopPosesEachFrameAndNamesTheOneItCannotRead) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  PoseOptions o;
  o.track = true;
  const navigation::StationSurvey survey{36.06, 120.32, 12.5,
                                         navigation::CompassReading{270.0, 0.0, 0.0}};
  const std::filesystem::path survey_file =
      std::filesystem::path(::testing::TempDir()) / "pose_frames_survey.yaml";
  std::ofstream(survey_file) << "latitude_deg: 36.06\nlongitude_deg: 120.32\n"
                                "depth_m: 12.5\nheading_deg: 270\n";
  o.survey_path = survey_file.string();
  std::string error;
  auto poser = FramePoser::Create(FixtureCamera(), layout, o, &error);
  ASSERT_TRUE(poser) << error;
  const std::vector<double> ranges = {3000.0, 3100.0, 0.0, 3300.0};
  std::vector<FramePose> seen;
  const FramesResult run = PoseFrames(
      *poser, RenderedFrames(layout, ranges),
      [&](const FramePose& pose, const cv::Mat&, std::string*) {
        seen.push_back(pose);
        return true;
      },
      /*keep_sequence=*/true);
  ASSERT_TRUE(run.ok()) << run.message;
  EXPECT_EQ(run.frames, 4);
  ASSERT_EQ(run.sequence.size(), 4u);
  ASSERT_EQ(seen.size(), 4u);
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const FramePose& f = seen[i];
    EXPECT_EQ(f.frame, "frame" + std::to_string(i + 1));
    if (ranges[i] == 0.0) {
      EXPECT_EQ(f.lights.status, lights::FrameStatus::kInvalidImage);
      // The detection says so too (its JSON said "ok" for an unreadable frame).
      EXPECT_EQ(f.lights.detection.status, lights::DetectionStatus::kInvalidImage);
      EXPECT_EQ(f.lights.message, "frame3: cannot read as an image");
      EXPECT_FALSE(f.has_pose());
      EXPECT_FALSE(f.navigation);
      continue;
    }
    ASSERT_TRUE(f.has_pose()) << f.lights.status << " " << f.lights.message;
    EXPECT_EQ(f.matched_ids.size(), 8u);
    const Rigid3d truth = Approach(ranges[i]);
    const Rigid3d& best = f.lights.match.estimate.candidates[0].cam_from_station;
    // Rendered centroids: well under 0.5 % of the range.
    EXPECT_LT((best.translation - truth.translation).norm(), 0.005 * ranges[i]);
    ASSERT_TRUE(f.navigation);
    const navigation::NavigationFix truth_fix =
        navigation::CameraNavigationFix(survey, truth.Inverse().translation);
    EXPECT_NEAR(f.navigation->depth_m, truth_fix.depth_m, 0.005 * ranges[i] / 1000.0);
    EXPECT_LT((f.navigation->ned_from_station_m - truth_fix.ned_from_station_m).norm(),
              0.005 * ranges[i] / 1000.0);
  }
  // Tracking: the unreadable frame never reaches the pipeline, so the track
  // goes on from the frame before it.
  EXPECT_EQ(seen[0].lights.tracking, lights::TrackingState::kStarted);
  EXPECT_EQ(seen[1].lights.tracking, lights::TrackingState::kTracked);
  EXPECT_EQ(seen[3].lights.tracking, lights::TrackingState::kTracked);
}

TEST(PoseFrames, ASinkThatFailsStopsTheRunAndNoFramesIsAStatus) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  std::string error;
  auto poser = FramePoser::Create(FixtureCamera(), layout, {}, &error);
  ASSERT_TRUE(poser) << error;
  int calls = 0;
  const FramesResult stopped = PoseFrames(
      *poser, RenderedFrames(layout, {4000.0, 5000.0}),
      [&](const FramePose&, const cv::Mat&, std::string* why) {
        ++calls;
        *why = "disk full";
        return false;
      },
      false);
  EXPECT_EQ(stopped.status, FramesStatus::kStopped);
  EXPECT_EQ(stopped.message, "disk full");
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(stopped.frames, 1);
  const FramesResult none = PoseFrames(
      *poser, RenderedFrames(layout, {}),
      [](const FramePose&, const cv::Mat&, std::string*) { return true; }, false);
  EXPECT_EQ(none.status, FramesStatus::kNoFrames);
  EXPECT_EQ(none.frames, 0);
}

TEST(PoseFrames, EachDetectorChoiceStillPosesARenderedFrame) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  const Rigid3d truth = Approach(5000.0);
  const cv::Mat image =
      render::RenderStation(FixtureCamera(), layout, truth, render::RenderOptions{})
          .image;
  std::vector<PoseOptions> choices(5);
  choices[0].merge =
      lights::MergeMethod::kKMeans;  // the paper's merging, as many clusters as lights
  choices[1].merge = lights::MergeMethod::kNone;
  choices[2].channel = lights::ChannelMode::kMax;
  choices[3].roi = {200, 100, 900, 760};
  choices[4].threshold_window_px = 64;
  choices[4].threshold_percent = 20.0;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    std::string error;
    auto poser = FramePoser::Create(FixtureCamera(), layout, choices[i], &error);
    ASSERT_TRUE(poser) << i << ": " << error;
    const FramePose f = poser->Process("f", image);
    ASSERT_TRUE(f.has_pose()) << i << ": " << f.lights.status << " " << f.lights.message;
    EXPECT_LT((f.lights.match.estimate.candidates[0].cam_from_station.translation -
               truth.translation)
                  .norm(),
              25.0)
        << i;  // 0.5 % of the range
  }
}

// A real camera's centres scatter more than their noise model says (the
// pool footage: 0.5-0.6 px where it states 0.2, docs/lights.md): the floor
// raises every light's sigma to it, the pose's covariance with them, and
// leaves the pose where it was (every light weighed alike on a clean render).
TEST(PoseFrames, TheCentroidSigmaFloorIsEveryLightsLeastSigmaAndTheCovariancesToo) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  const Rigid3d truth = Approach(5000.0);
  const cv::Mat image =
      render::RenderStation(FixtureCamera(), layout, truth, render::RenderOptions{})
          .image;
  auto run = [&](double floor_px) {
    PoseOptions o;
    o.centroid_sigma_floor_px = floor_px;
    o.given.insert("--centroid-sigma-floor");
    std::string error;
    auto poser = FramePoser::Create(FixtureCamera(), layout, o, &error);
    EXPECT_TRUE(poser) << error;
    return poser->Process("f", image);
  };
  const FramePose own = run(0.02), floored = run(0.5);
  ASSERT_TRUE(own.has_pose() && floored.has_pose());
  double least = HUGE_VAL, own_most = 0.0;
  for (const lights::Blob& b : floored.lights.detection.blobs)
    least = std::min(least, b.centroid_sigma_px);
  for (const lights::Blob& b : own.lights.detection.blobs)
    own_most = std::max(own_most, b.centroid_sigma_px);
  EXPECT_GE(least, 0.5);
  EXPECT_LT(own_most, 0.5);  // else the floor would change nothing here
  const auto& a = own.lights.match.estimate;
  const auto& b = floored.lights.match.estimate;
  // Range variance: every sigma 0.5 where each was below it.
  EXPECT_GT(b.covariance.covariance(5, 5), 4.0 * a.covariance.covariance(5, 5));
  EXPECT_LT((a.candidates[0].cam_from_station.translation -
             b.candidates[0].cam_from_station.translation)
                .norm(),
            2.0);
}

TEST(PoseFrames, AFieldIsPosedWithTheFieldsCamera) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  const CameraModel camera = FixtureCamera();
  const Rigid3d truth = Approach(5000.0);
  const cv::Mat frame =
      render::RenderStation(camera, layout, truth, render::RenderOptions{}).image;
  PoseOptions o;
  o.field = VideoField::kEven;
  std::string error;
  auto poser = FramePoser::Create(camera, layout, o, &error);
  ASSERT_TRUE(poser) << error;
  EXPECT_EQ(poser->pipeline_camera().height_px, camera.height_px / 2);
  EXPECT_DOUBLE_EQ(poser->pipeline_camera().fy_px, camera.fy_px / 2.0);
  cv::Mat seen;
  const FramePose f = poser->Process("f", frame, "", &seen);
  EXPECT_EQ(seen.rows, frame.rows / 2);
  ASSERT_TRUE(f.has_pose()) << f.lights.status << " " << f.lights.message;
  // Half the rows: the vertical centroid is half as well sampled; 1 % of range.
  EXPECT_LT((f.lights.match.estimate.candidates[0].cam_from_station.translation -
             truth.translation)
                .norm(),
            50.0);
}

TEST(PoseFrames, TheWritersPrintWhatWasMeasured) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  const render::RenderedFrame rendered = render::RenderStation(
      FixtureCamera(), layout, Approach(4000.0), render::RenderOptions{});
  std::string error;
  auto poser = FramePoser::Create(FixtureCamera(), layout, {}, &error);
  ASSERT_TRUE(poser) << error;
  const FramePose f = poser->Process("f", rendered.image);
  ASSERT_TRUE(f.has_pose());
  const nlohmann::json j = FramePoseJson(f, layout, false, false);
  EXPECT_EQ(j["status"], FrameStatusName(f.lights.status));
  EXPECT_EQ(j["solver"], "dockbench-lights");
  EXPECT_EQ(j["num_points"], 8);
  EXPECT_FALSE(j.contains("tracking"));
  const Eigen::Vector3d t =
      f.lights.match.estimate.candidates[0].cam_from_station.translation;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(j["pose"]["t_cam_station_mm"][k], t[k]);
  // Every matched light's measured centre, next to where it was drawn.
  ASSERT_EQ(j["lights"].size(), 8u);
  for (const auto& light : j["lights"]) {
    const int index = layout.IndexOf(light["id"]);
    ASSERT_GE(index, 0);
    const Eigen::Vector2d drawn = rendered.lights[index].pixel;
    EXPECT_LT((Eigen::Vector2d(light["pixel"][0], light["pixel"][1]) - drawn).norm(),
              0.5);
  }
  EXPECT_EQ(j["residuals_px"].size(), 8u);
  EXPECT_TRUE(j["sigma"].contains("x_mm"));
  const std::string header = FramePoseCsvHeader();
  const std::string row = FramePoseCsvRow(f);
  EXPECT_EQ(CsvFields(row), CsvFields(header.substr(0, header.size() - 1)));
  EXPECT_EQ(row.find("nan"), std::string::npos);
  EXPECT_NE(row.find(",0;1;2;3;4;5;6;7,"), std::string::npos) << row;
  // Annotation: a BGR image of the frame's size.
  const cv::Mat drawn =
      AnnotateFrame(rendered.image, poser->pipeline_camera(), layout, f.lights);
  EXPECT_EQ(drawn.type(), CV_8UC3);
  EXPECT_EQ(drawn.size(), rendered.image.size());
}

// The whole camera-frames run (pose_run.h): output lines, annotated frames
// by name, the first frame's size checked against the camera, the summary.
TEST(PoseCameraFrames, RunsEveryFrameIntoTheOutputAndNamesTheAnnotatedOnes) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  std::string error;
  auto poser = FramePoser::Create(FixtureCamera(), layout, PoseOptions{}, &error);
  ASSERT_TRUE(poser) << error;
  CameraFramesRunSettings settings;
  settings.annotate = true;
  settings.keep_sequence = true;
  std::vector<std::string> drawn;
  const AnnotatedFrameSink annotated =
      [&](const std::string& name, const std::vector<unsigned char>& png, std::string*) {
        EXPECT_GT(png.size(), 1000u);
        drawn.push_back(name);
        return true;
      };
  int progress = 0;
  const CameraFramesRun run =
      PoseCameraFrames(*poser, RenderedFrames(layout, {3000.0, 0.0, 3200.0}), settings,
                       annotated, [&](int n) { progress = n; });
  ASSERT_TRUE(run.ok()) << run.message;
  EXPECT_EQ(run.frames, 3);
  EXPECT_EQ(progress, 3);
  EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 3);
  EXPECT_EQ(drawn, (std::vector<std::string>{"frame1.png", "frame3.png"}));
  EXPECT_EQ(run.sequence.size(), 3u);
  EXPECT_EQ(run.frames_by_status.at("ok"), 2);
  EXPECT_EQ(run.frames_by_status.at("invalid_image"), 1);
  EXPECT_EQ(run.pipeline_ms.size(), 2u);  // the unreadable frame has no time
  EXPECT_EQ(run.Summary().rfind("pose: 3 frame(s) in ", 0), 0u) << run.Summary();
  EXPECT_NE(run.Summary().find("): invalid_image 1, ok 2"), std::string::npos)
      << run.Summary();
  // CSV: the header, then a row a frame.
  settings = {};
  settings.format = PoseOutputFormat::kCsv;
  auto csv_poser = FramePoser::Create(FixtureCamera(), layout, PoseOptions{}, &error);
  const CameraFramesRun csv =
      PoseCameraFrames(*csv_poser, RenderedFrames(layout, {3000.0}), settings);
  EXPECT_EQ(csv.output.rfind(FramePoseCsvHeader(), 0), 0u);
  EXPECT_EQ(std::count(csv.output.begin(), csv.output.end(), '\n'), 2);
}

TEST(PoseCameraFrames, AWrongCameraAnUnreadableSingleImageAndNoFramesStopTheRun) {
  const Layout layout = FixtureLayout("ring8_distinguished");
  CameraModel small = FixtureCamera();
  small.width_px /= 2;
  small.height_px /= 2;
  small.cx_px /= 2;
  small.cy_px /= 2;
  std::string error;
  auto poser = FramePoser::Create(small, layout, PoseOptions{}, &error);
  ASSERT_TRUE(poser) << error;
  CameraFramesRunSettings settings;
  settings.camera_path = "half.yaml";
  const CameraFramesRun wrong =
      PoseCameraFrames(*poser, RenderedFrames(layout, {3000.0}), settings);
  EXPECT_EQ(wrong.status, CameraFramesRunStatus::kWrongCamera);
  EXPECT_EQ(wrong.message,
            "frame1: the image is 1280 x 960 px, the camera file half.yaml is for 640 x "
            "480 px: give the camera of these images");
  EXPECT_TRUE(wrong.output.empty());
  poser = FramePoser::Create(FixtureCamera(), layout, PoseOptions{}, &error);
  settings.single_image = true;
  const CameraFramesRun unreadable =
      PoseCameraFrames(*poser, RenderedFrames(layout, {0.0}), settings);
  EXPECT_EQ(unreadable.status, CameraFramesRunStatus::kStopped);
  EXPECT_EQ(unreadable.message, "frame1: cannot read as an image");
  const CameraFramesRun none = PoseCameraFrames(*poser, RenderedFrames(layout, {}), {});
  EXPECT_EQ(none.status, CameraFramesRunStatus::kNoFrames);
}

// A run where most frames find no station names the documented options
// that would cure it (issue 34: the pool footage with --help's options gave
// 0 poses of 300 and said nothing).
TEST(PoseCameraFrames, MostFramesWithoutAStationNameTheOptionsThatWouldCureIt) {
  // Frames of a 12-light ring, matched against the paper's 8 blue lights.
  const Layout shown = FixtureLayout("ring12");
  const Layout expected = FixtureLayout("paper_ring8");
  auto index = std::make_shared<int>(0);
  const io::FrameReader frames = [=](std::string* name, cv::Mat* image,
                                     std::string* error) {
    if (*index >= 3) return false;
    *name = "frame" + std::to_string((*index)++);
    error->clear();
    *image =
        render::RenderStation(FixtureCamera(), shown, Approach(4000.0 + 100 * *index),
                              render::RenderOptions{})
            .image;
    return true;
  };
  PoseOptions o;
  o.colour_key = lights::ColourKeyChoice::kOff;
  std::string error;
  auto poser = FramePoser::Create(FixtureCamera(), expected, o, &error);
  ASSERT_TRUE(poser) << error;
  const CameraFramesRun run = PoseCameraFrames(*poser, frames, {});
  ASSERT_TRUE(run.ok()) << run.message;
  EXPECT_EQ(run.frames_by_status.count("ok"), 0u) << run.Summary();
  std::string hints;
  for (const auto& h : run.hints) hints += h + "\n";
  EXPECT_NE(hints.find("--colour-key layout"), std::string::npos) << run.Summary();
  EXPECT_NE(run.Summary().find("\npose: hint: "), std::string::npos);
  // A run that works has no hint.
  auto good = FramePoser::Create(FixtureCamera(), FixtureLayout("ring8_distinguished"),
                                 PoseOptions{}, &error);
  ASSERT_TRUE(good) << error;
  const CameraFramesRun fine = PoseCameraFrames(
      *good, RenderedFrames(FixtureLayout("ring8_distinguished"), {3000.0, 3100.0}), {});
  EXPECT_TRUE(fine.hints.empty()) << fine.Summary();
}

// The attitude prior's hint gives a sigma that decides between the layout's
// relabelings: the paper's uniform ring is 45 deg from itself, and a 20 deg
// prior (the pool station's, 90 deg) leaves its frames ambiguous.
TEST(PoseCameraFrames, TheAttitudePriorsHintFitsTheLayoutsSymmetry) {
  const Layout ring = FixtureLayout("paper_ring8");
  auto run_with = [&](double sigma_deg) {
    PoseOptions o;
    o.attitude_prior = AttitudePrior{-4.0, 20.0, sigma_deg};  // the frames' pitch, roll
    std::string error;
    auto poser = FramePoser::Create(FixtureCamera(), ring, o, &error);
    EXPECT_TRUE(poser) << error;
    return PoseCameraFrames(*poser, RenderedFrames(ring, {5000.0, 6000.0, 7000.0}), {});
  };
  const CameraFramesRun wide = run_with(20.0);
  std::string hints;
  for (const auto& h : wide.hints) hints += h + "\n";
  EXPECT_NE(hints.find("relabelings, 45 deg apart; a sigma of at most 10 deg"),
            std::string::npos)
      << wide.Summary();
  const CameraFramesRun tight = run_with(10.0);
  EXPECT_EQ(tight.frames_by_status.count("ambiguous"), 0u) << tight.Summary();
  EXPECT_TRUE(tight.hints.empty()) << tight.Summary();
}

// --colour-key auto, the default: the layout's colour when every light has
// one; the threshold where the key finds no light, when a threshold option
// is given, or when the layout has no single colour.
TEST(PoseFrames, TheColourKeyIsTheDefaultWhereItCanActAndTheThresholdElsewhere) {
  const CameraModel camera = FixtureCamera();
  const Layout blue = FixtureLayout("paper_ring8");
  std::string error;
  PoseOptions o;  // auto
  auto p = PipelineOptionsOf(camera, blue, o, &error);
  ASSERT_TRUE(p) << error;
  EXPECT_EQ(p->detector.colour_key.colour, "blue");
  EXPECT_TRUE(p->detector.colour_key.fall_back_to_threshold);
  o.given = {"--threshold-window"};
  p = PipelineOptionsOf(camera, blue, o, &error);
  ASSERT_TRUE(p) << error;
  EXPECT_FALSE(p->detector.colour_key.enabled());
  o = {};
  p = PipelineOptionsOf(camera, FixtureLayout("ring8_distinguished"), o, &error);
  ASSERT_TRUE(p) << error;  // no single colour: the threshold, and no error
  EXPECT_FALSE(p->detector.colour_key.enabled());
  // The lights neutral in a colour frame (a camera without the halo's
  // colour): the key finds none, the threshold does.
  const cv::Mat rendered =
      render::RenderStation(camera, blue, Approach(4000.0), render::RenderOptions{})
          .image;
  cv::Mat gray, frame;
  cv::cvtColor(rendered, gray, cv::COLOR_BGR2GRAY);
  cv::cvtColor(gray, frame, cv::COLOR_GRAY2BGR);
  lights::DetectorOptions keyed;
  keyed.colour_key.colour = "blue";
  EXPECT_EQ(lights::DetectLights(frame, keyed).status,
            lights::DetectionStatus::kNoLights);
  keyed.colour_key.fall_back_to_threshold = true;
  const lights::LightDetection d = lights::DetectLights(frame, keyed);
  EXPECT_EQ(d.status, lights::DetectionStatus::kOk) << d.message;
  EXPECT_FALSE(d.colour_keyed);
  EXPECT_EQ(d.blobs.size(), blue.landmarks.size());
}

}  // namespace
}  // namespace dockbench::workflow
