// The image pipeline per 1280 x 960 frame on one core (OpenCV's own threads
// off), stage by stage, next to OpenCV's adaptiveThreshold on the same
// image (mean over the same window, the closest OpenCV has to Bradley-Roth).
// Frames are rendered (render/) at 3, 8 and 15 m in clear water, with the
// reflection and three lamps in the "cluttered" variant.
#include <benchmark/benchmark.h>

#include <map>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "dockbench/lights/frame.h"
#include "dockbench/pose/camera_io.h"
#include "dockbench/pose/synthetic.h"
#include "dockbench/render/render.h"

namespace dockbench {
namespace {

struct Scene {
  CameraModel camera;
  Layout layout;
  cv::Mat image;
};

const Scene& GetScene(int range_m, bool cluttered) {
  static std::map<std::pair<int, bool>, Scene> scenes;
  auto it = scenes.find({range_m, cluttered});
  if (it != scenes.end()) return it->second;
  std::string error;
  Scene s;
  s.camera = *ReadCameraFile(DOCKBENCH_FIXTURES_DIR "/cameras/synthetic_1280x960.yaml", &error);
  s.layout = *ReadLayoutFile(DOCKBENCH_FIXTURES_DIR "/layouts/ring8_distinguished.yaml", &error);
  RenderOptions o;
  if (cluttered) {
    o.surface = WaterSurface{};
    o.surface->height_above_station_mm = 1500.0;
    o.random_lamps = 3;
  }
  const Rigid3d pose = MakeCamFromStation({8.0, -5.0, 3.0}, {150.0, 600.0, 1000.0 * range_m});
  s.image = RenderStation(s.camera, s.layout, pose, o).image;
  return scenes.emplace(std::make_pair(range_m, cluttered), s).first->second;
}

void SingleCore() { cv::setNumThreads(1); }

void BM_Channel(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(8, false);
  for (auto _ : state) benchmark::DoNotOptimize(SelectChannel(s.image, ChannelSelection{}));
}

void BM_BradleyRoth(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(8, false);
  const cv::Mat channel = SelectChannel(s.image, ChannelSelection{});
  const BackgroundStats bg = EstimateBackground(channel);
  for (auto _ : state) benchmark::DoNotOptimize(BradleyRothThreshold(channel, ThresholdOptions{}, bg));
}

void BM_BradleyRothWithBackground(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(8, false);
  const cv::Mat channel = SelectChannel(s.image, ChannelSelection{});
  for (auto _ : state)
    benchmark::DoNotOptimize(BradleyRothThreshold(channel, ThresholdOptions{}, EstimateBackground(channel)));
}

void BM_OpenCvAdaptiveThreshold(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(8, false);
  const cv::Mat channel = SelectChannel(s.image, ChannelSelection{});
  const int window = (std::max(channel.cols, channel.rows) / 8) | 1;
  cv::Mat out;
  for (auto _ : state) {
    cv::adaptiveThreshold(channel, out, 255, cv::ADAPTIVE_THRESH_MEAN_C, cv::THRESH_BINARY, window, -10);
    benchmark::DoNotOptimize(out.data);
  }
}

void BM_OpenCvComponentsWholeFrame(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(8, false);
  const cv::Mat channel = SelectChannel(s.image, ChannelSelection{});
  const cv::Mat mask = BradleyRothThreshold(channel, ThresholdOptions{}, EstimateBackground(channel));
  cv::Mat labels, stats, centroids;
  for (auto _ : state)
    benchmark::DoNotOptimize(cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S));
}

void BM_Detect(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(static_cast<int>(state.range(0)), state.range(1) != 0);
  for (auto _ : state) benchmark::DoNotOptimize(DetectLights(s.image, DetectorOptions{}));
}

void BM_Match(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(static_cast<int>(state.range(0)), state.range(1) != 0);
  const LightDetection d = DetectLights(s.image, DetectorOptions{});
  std::string error;
  const auto matcher = LightMatcher::Create(s.camera, s.layout, MatchOptions{}, &error);
  for (auto _ : state) benchmark::DoNotOptimize(matcher->Match(d.blobs, d.colour));
}

void BM_WholeFrame(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(static_cast<int>(state.range(0)), state.range(1) != 0);
  std::string error;
  auto pipeline = FramePipeline::Create(s.camera, s.layout, FramePipelineOptions{}, &error);
  for (auto _ : state) benchmark::DoNotOptimize(pipeline->Process(s.image));
}

void BM_WholeFrameTracked(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(static_cast<int>(state.range(0)), state.range(1) != 0);
  std::string error;
  FramePipelineOptions o;
  o.track = true;
  auto pipeline = FramePipeline::Create(s.camera, s.layout, o, &error);
  pipeline->Process(s.image);  // seeds the track
  for (auto _ : state) benchmark::DoNotOptimize(pipeline->Process(s.image));
}

void Scenes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"range_m", "cluttered"});
  for (int r : {3, 8, 15}) b->Args({r, 0});
  b->Args({8, 1});
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_Channel)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BradleyRoth)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BradleyRothWithBackground)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvAdaptiveThreshold)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvComponentsWholeFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Detect)->Apply(Scenes);
BENCHMARK(BM_Match)->Apply(Scenes);
BENCHMARK(BM_WholeFrame)->Apply(Scenes);
BENCHMARK(BM_WholeFrameTracked)->Apply(Scenes);

}  // namespace
}  // namespace dockbench

BENCHMARK_MAIN();
