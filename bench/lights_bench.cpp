// The image pipeline per 1280 x 960 frame on one core (OpenCV's own threads
// off), stage by stage, next to OpenCV's adaptiveThreshold on the same
// image (mean over the same window, the closest OpenCV has to Bradley-Roth).
// Frames are rendered (render/) at 3, 8 and 15 m in clear water, with the
// reflection and three lamps in the "cluttered" variant.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>
#include <tuple>

#include "dockbench/io/camera_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/io/report_format.h"
#include "dockbench/lights/frame.h"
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
  s.camera = *io::ReadCameraFile(
      DOCKBENCH_FIXTURES_DIR "/cameras/synthetic_1280x960.yaml", &error);
  s.layout = *io::ReadLayoutFile(
      DOCKBENCH_FIXTURES_DIR "/layouts/ring8_distinguished.yaml", &error);
  render::RenderOptions o;
  if (cluttered) {
    o.surface = render::WaterSurface{};
    o.surface->height_above_station_mm = 1500.0;
    o.random_lamps = 3;
  }
  const Rigid3d pose =
      MakeCamFromStation({8.0, -5.0, 3.0}, {150.0, 600.0, 1000.0 * range_m});
  s.image = render::RenderStation(s.camera, s.layout, pose, o).image;
  return scenes.emplace(std::make_pair(range_m, cluttered), s).first->second;
}

void SingleCore() { cv::setNumThreads(1); }

void BM_Channel(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(8, false);
  for (auto _ : state)
    benchmark::DoNotOptimize(lights::SelectChannel(s.image, lights::ChannelSelection{}));
}

void BM_BradleyRoth(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(8, false);
  const cv::Mat channel = lights::SelectChannel(s.image, lights::ChannelSelection{});
  const lights::BackgroundStats bg = lights::EstimateBackground(channel);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        lights::BradleyRothThreshold(channel, lights::ThresholdOptions{}, bg));
}

// The same with the frame's floor alone (ThresholdOptions::local_floor off):
// what the local floor costs.
void BM_BradleyRothFrameFloor(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(8, false);
  const cv::Mat channel = lights::SelectChannel(s.image, lights::ChannelSelection{});
  const lights::BackgroundStats bg = lights::EstimateBackground(channel);
  lights::ThresholdOptions frame_floor;
  frame_floor.local_floor = false;
  for (auto _ : state)
    benchmark::DoNotOptimize(lights::BradleyRothThreshold(channel, frame_floor, bg));
}

void BM_BradleyRothWithBackground(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(8, false);
  const cv::Mat channel = lights::SelectChannel(s.image, lights::ChannelSelection{});
  for (auto _ : state)
    benchmark::DoNotOptimize(lights::BradleyRothThreshold(
        channel, lights::ThresholdOptions{}, lights::EstimateBackground(channel)));
}

void BM_OpenCvAdaptiveThreshold(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(8, false);
  const cv::Mat channel = lights::SelectChannel(s.image, lights::ChannelSelection{});
  const int window = (std::max(channel.cols, channel.rows) / 8) | 1;
  cv::Mat out;
  for (auto _ : state) {
    cv::adaptiveThreshold(channel, out, 255, cv::ADAPTIVE_THRESH_MEAN_C,
                          cv::THRESH_BINARY, window, -10);
    benchmark::DoNotOptimize(out.data);
  }
}

void BM_OpenCvComponentsWholeFrame(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(8, false);
  const cv::Mat channel = lights::SelectChannel(s.image, lights::ChannelSelection{});
  const cv::Mat mask = lights::BradleyRothThreshold(channel, lights::ThresholdOptions{},
                                                    lights::EstimateBackground(channel));
  cv::Mat labels, stats, centroids;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S));
}

void BM_Detect(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(static_cast<int>(state.range(0)), state.range(1) != 0);
  // Buffers reused frame to frame, as FramePipeline does.
  lights::DetectorWorkspace workspace;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        lights::DetectLights(s.image, lights::DetectorOptions{}, &workspace));
}

void BM_Match(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(static_cast<int>(state.range(0)), state.range(1) != 0);
  const lights::LightDetection d =
      lights::DetectLights(s.image, lights::DetectorOptions{});
  std::string error;
  const auto matcher =
      lights::LightMatcher::Create(s.camera, s.layout, lights::MatchOptions{}, &error);
  for (auto _ : state) benchmark::DoNotOptimize(matcher->Match(d.blobs, d.colour));
}

void BM_WholeFrame(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(static_cast<int>(state.range(0)), state.range(1) != 0);
  std::string error;
  auto pipeline = lights::FramePipeline::Create(s.camera, s.layout,
                                                lights::FramePipelineOptions{}, &error);
  for (auto _ : state) benchmark::DoNotOptimize(pipeline->Process(s.image));
}

void BM_WholeFrameTracked(benchmark::State& state) {
  SingleCore();
  const Scene& s = GetScene(static_cast<int>(state.range(0)), state.range(1) != 0);
  std::string error;
  lights::FramePipelineOptions o;
  o.track = true;
  auto pipeline = lights::FramePipeline::Create(s.camera, s.layout, o, &error);
  pipeline->Process(s.image);  // seeds the track
  for (auto _ : state) benchmark::DoNotOptimize(pipeline->Process(s.image));
}

// The real pool footage (../shared/data/donn-pool via DOCKBENCH_SHARED_DATA;
// skipped without it): the ten frames 6110-6119 in turn, colour-keyed, with
// the drawing's layout and the pose prior docs/lights.md uses.
struct PoolFootage {
  std::string frames_dir;  // DOCKBENCH_SHARED_DATA/donn-pool/frames
  CameraModel camera;
  Layout layout;
  std::vector<cv::Mat> frames;
  lights::FramePipelineOptions options;
};

const PoolFootage* GetPoolFootage() {
  static std::optional<PoolFootage> pool;
  static bool tried = false;
  if (tried) return pool ? &*pool : nullptr;
  tried = true;
  const char* root = std::getenv("DOCKBENCH_SHARED_DATA");
  if (!root || !*root) return nullptr;
  PoolFootage p;
  p.frames_dir = std::string(root) + "/donn-pool/frames";
  std::string error;
  p.camera = *io::ReadCameraFile(DOCKBENCH_FIXTURES_DIR "/cameras/donn_pool_720x576.yaml",
                                 &error);
  p.layout = *io::ReadLayoutFile(
      DOCKBENCH_FIXTURES_DIR "/layouts/donn_pool_station_drawing.yaml", &error);
  for (int n = 6110; n <= 6119; ++n) {
    cv::Mat m = cv::imread(p.frames_dir + "/frame_" + std::to_string(n) + ".jpg");
    if (m.empty()) return nullptr;
    p.frames.push_back(m);
  }
  lights::ChooseColourKey(lights::ColourKeyChoice::kLayout, p.layout,
                          &p.options.detector.colour_key, &error);
  p.options.match.attitude_prior = AttitudePrior{0.0, 0.0, 20.0};
  p.options.match.layout_sigma_mm = 40.0;
  pool = std::move(p);
  return &*pool;
}

// One core, and the pool footage or the benchmark skipped (nullptr).
const PoolFootage* PoolOrSkip(benchmark::State& state) {
  SingleCore();
  const PoolFootage* p = GetPoolFootage();
  if (!p) state.SkipWithError("DOCKBENCH_SHARED_DATA/donn-pool not available");
  return p;
}

// The pool options' pipeline, tracking when state.range(0) says so.
std::optional<lights::FramePipeline> PoolPipeline(const PoolFootage& p,
                                                  const benchmark::State& state) {
  lights::FramePipelineOptions o = p.options;
  o.track = state.range(0) != 0;
  std::string error;
  return lights::FramePipeline::Create(p.camera, p.layout, o, &error);
}

void BM_PoolDetect(benchmark::State& state) {
  const PoolFootage* p = PoolOrSkip(state);
  if (!p) return;
  std::size_t k = 0;
  lights::DetectorWorkspace workspace;  // reused, as FramePipeline does
  for (auto _ : state)
    benchmark::DoNotOptimize(lights::DetectLights(p->frames[k++ % p->frames.size()],
                                                  p->options.detector, &workspace));
}

void BM_PoolWholeFrame(benchmark::State& state) {
  const PoolFootage* p = PoolOrSkip(state);
  if (!p) return;
  auto pipeline = PoolPipeline(*p, state);
  std::size_t k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(pipeline->Process(p->frames[k++ % p->frames.size()]));
}

// Every frame of the ten clips (300 frames), each JPEG decoded outside the
// timing: per frame the time of Process (detection through pose), whose
// median, 90th percentile and worst the counters give: issue 14's targets
// are a median under 3 ms and the worst under 20 ms. tracked: each clip a
// sequence from its first frame, which is searched without a prediction
// (the re-acquisitions too); untracked: every frame searched. The run's
// first Process (the process's first use of OpenCV and of fresh memory, once
// per run) is made before the timing.
void BM_PoolFootage(benchmark::State& state) {
  const PoolFootage* p = PoolOrSkip(state);
  if (!p) return;
  static std::vector<std::vector<std::vector<uchar>>> clips;  // JPEG bytes per clip
  if (clips.empty())
    for (int first = 6001; first <= 6901; first += 100) {
      clips.emplace_back();
      for (int n = first; n < first + 30; ++n) {
        std::ifstream in(p->frames_dir + "/frame_" + std::to_string(n) + ".jpg",
                         std::ios::binary);
        clips.back().emplace_back(std::istreambuf_iterator<char>(in),
                                  std::istreambuf_iterator<char>());
        if (clips.back().back().empty()) {
          clips.clear();
          state.SkipWithError("a donn-pool frame is missing");
          return;
        }
      }
    }
  auto pipeline = PoolPipeline(*p, state);
  pipeline->Process(p->frames.front());
  std::vector<double> ms;
  for (auto _ : state) {
    ms.clear();
    double total_ms = 0.0;
    for (const auto& clip : clips) {
      pipeline->ResetTrack();
      for (const auto& jpeg : clip) {
        const cv::Mat image = cv::imdecode(jpeg, cv::IMREAD_COLOR);
        const auto t0 = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(pipeline->Process(image));
        const std::chrono::duration<double, std::milli> d =
            std::chrono::steady_clock::now() - t0;
        ms.push_back(d.count());
        total_ms += d.count();
      }
    }
    state.SetIterationTime(total_ms / 1000.0);
  }
  std::sort(ms.begin(), ms.end());
  const auto at = [&](double q) {
    return ms[static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1))];
  };
  state.counters["frames"] = static_cast<double>(ms.size());
  state.counters["median_ms"] = at(0.5);
  state.counters["p90_ms"] = at(0.9);
  state.counters["worst_ms"] = ms.back();
}

void Scenes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"range_m", "cluttered"});
  for (int r : {3, 8, 15}) b->Args({r, 0});
  b->Args({8, 1});
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_Channel)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BradleyRoth)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BradleyRothFrameFloor)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BradleyRothWithBackground)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvAdaptiveThreshold)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvComponentsWholeFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Detect)->Apply(Scenes);
BENCHMARK(BM_Match)->Apply(Scenes);
BENCHMARK(BM_WholeFrame)->Apply(Scenes);
BENCHMARK(BM_WholeFrameTracked)->Apply(Scenes);
BENCHMARK(BM_PoolDetect)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PoolWholeFrame)
    ->ArgName("tracked")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PoolFootage)
    ->ArgName("tracked")
    ->Arg(0)
    ->Arg(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// Captures each run's wall and CPU time per iteration for the Markdown table.
class CapturingReporter : public benchmark::ConsoleReporter {
 public:
  // Without colour codes: the output is kept in docs/bench, and
  // --benchmark_color only reaches the library's own reporter.
  CapturingReporter() : ConsoleReporter(OO_Tabular) {}
  std::vector<std::tuple<std::string, double, double>> rows;  // name, wall ms, CPU ms
  std::map<std::string, benchmark::UserCounters> counters;    // of those that have them
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs)
      if (r.run_type == Run::RT_Iteration && !r.error_occurred) {
        rows.emplace_back(r.benchmark_name(), r.GetAdjustedRealTime(),
                          r.GetAdjustedCPUTime());
        if (!r.counters.empty()) counters[r.benchmark_name()] = r.counters;
      }
    ConsoleReporter::ReportRuns(runs);
  }
};

using io::report_format::Fixed;

}  // namespace
}  // namespace dockbench

// --markdown=FILE: the table docs/benchmarks.md quotes, from this very run,
// so the two cannot disagree.
int main(int argc, char** argv) {
  using namespace dockbench;
  std::string markdown;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--markdown=", 11) == 0)
      markdown = argv[i] + 11;
    else
      rest.push_back(argv[i]);
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  CapturingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  if (markdown.empty()) return 0;
  std::map<std::string, std::pair<double, double>> t;
  for (const auto& [name, wall, cpu] : reporter.rows) t[name] = {wall, cpu};
  std::ostringstream md;
  md << "<!-- Generated by: ./build/bench/lights_bench --markdown=" << markdown
     << " (one core; times per iteration in ms; wall = the Time column of lights.txt) "
        "-->\n\n";
  md << "| benchmark | wall (ms) | CPU (ms) |\n|---|---:|---:|\n";
  for (const auto& [name, wall, cpu] : reporter.rows)
    md << "| " << name << " | " << Fixed(wall, 3) << " | " << Fixed(cpu, 3) << " |\n";
  auto ratio = [&](const char* ours, const char* peer, const char* what) {
    if (!t.count(ours) || !t.count(peer)) return;
    md << "\n"
       << what << ": " << Fixed(t[peer].first / t[ours].first, 2) << "x (wall "
       << Fixed(t[ours].first, 3) << " vs " << Fixed(t[peer].first, 3) << " ms).";
  };
  if (!reporter.counters.empty()) {
    md << "\nPer frame (BM_PoolFootage: every frame of the pool footage; the row above "
          "is the whole footage's total):\n\n| benchmark | frames | median (ms) | 90 % "
          "(ms) "
          "| worst (ms) |\n|---|---:|---:|---:|---:|\n";
    for (auto& [name, c] : reporter.counters)
      md << "| " << name << " | " << Fixed(c["frames"].value, 0) << " | "
         << Fixed(c["median_ms"].value, 2) << " | " << Fixed(c["p90_ms"].value, 2)
         << " | " << Fixed(c["worst_ms"].value, 2) << " |\n";
  }
  md << "\n";
  ratio("BM_BradleyRoth", "BM_OpenCvAdaptiveThreshold",
        "Bradley-Roth threshold vs OpenCV adaptiveThreshold (MEAN_C, same window), "
        "OpenCV's time over ours");
  ratio("BM_BradleyRothFrameFloor", "BM_BradleyRoth",
        "\nBradley-Roth with the local floor vs the frame's floor alone, local over "
        "frame");
  ratio("BM_Detect/range_m:8/cluttered:0", "BM_OpenCvComponentsWholeFrame",
        "\nWhole detection at 8 m vs OpenCV's connected components alone on the whole "
        "frame, theirs over ours");
  md << "\n";
  std::ofstream(markdown) << md.str();
  return 0;
}
