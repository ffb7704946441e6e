// One tracker update (track/tracker.h: prediction, association, iterated
// update) against what a per-frame pipeline pays for the same frame: dockbench's
// RPnP + refinement and OpenCV's SQPnP and IPPE + solvePnPRefineLM, the peer
// users run per frame today. The pool camera (distortion), the pool station's
// eight lights on an approach from 10 m at 30 fps with 0.5 px of noise;
// 8, 4, 2 and 1 lights per frame (the per-frame solvers need 4); and with
// the layout known to 40 mm (the pool footage's option): the consider
// analysis of its error (tracker.h) rides along.
//
//   ./build/bench/track_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <random>

#include "dockbench/io/camera_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/peer/opencv_pnp.h"
#include "dockbench/pose/estimate.h"
#include "dockbench/track/tracker.h"
#include "track_sim.h"

namespace dockbench {
namespace {

struct Scenario {
  CameraModel camera;
  Layout layout;
  std::vector<track_sim::TruthFrame> truth;
  std::vector<track::TrackFrame> frames;  // all lights, identified
};

const Scenario& Scene() {
  static const Scenario s = [] {
    Scenario out;
    std::string error;
    const std::string fixtures = DOCKBENCH_FIXTURES_DIR;
    out.camera =
        *io::ReadCameraFile(fixtures + "/cameras/donn_pool_720x576.yaml", &error);
    out.layout =
        *io::ReadLayoutFile(fixtures + "/layouts/donn_pool_station_drawing.yaml", &error);
    // 10 m to 6 m at 0.5 m/s: all eight lights in view throughout.
    out.truth = track_sim::Approach(30.0, 10.0, 6.0, 0.5);
    std::mt19937_64 rng(33);
    for (const auto& t : out.truth)
      out.frames.push_back(track_sim::Observe(out.camera, out.layout, t, 0.5, rng, true));
    return out;
  }();
  return s;
}

// The frame with its first n lights; by_prediction: their ids dropped.
track::TrackFrame Take(const track::TrackFrame& all, int n, bool by_prediction) {
  track::TrackFrame f = all;
  f.blobs.resize(std::min<std::size_t>(n, f.blobs.size()));
  if (by_prediction)
    for (auto& b : f.blobs) b.light_id = -1;
  f.ids_given = !by_prediction;
  return f;
}

void BM_TrackerStep(benchmark::State& state) {
  const Scenario& s = Scene();
  const int lights = static_cast<int>(state.range(0));
  const bool by_prediction = state.range(1) != 0;
  track::TrackerOptions options;
  options.layout_sigma_mm = static_cast<double>(state.range(2));
  if (state.range(3) != 0) options.motion_model = track::MotionModel::kSinger;
  std::string error;
  std::optional<track::Tracker> tracker;
  std::size_t k = 0;
  auto restart = [&] {
    tracker = track::Tracker::Create(s.camera, s.layout, options, &error);
    track::TrackFrame first = s.frames[0];
    first.start_pose = s.truth[0].CamFromStation();
    tracker->Step(first);
    k = 1;
  };
  restart();
  for (auto _ : state) {
    if (k == s.frames.size()) {
      state.PauseTiming();
      restart();
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(tracker->Step(Take(s.frames[k++], lights, by_prediction)));
  }
  state.SetLabel(std::to_string(lights) + " lights, " +
                 (by_prediction ? "named by the prediction" : "ids given") +
                 (options.layout_sigma_mm > 0.0 ? ", layout to 40 mm" : "") +
                 (state.range(3) != 0 ? ", Singer's model" : ""));
}
// Lights, named by the prediction, the layout's sigma (mm), Singer's model.
BENCHMARK(BM_TrackerStep)
    ->Args({8, 0, 0, 0})
    ->Args({8, 1, 0, 0})
    ->Args({4, 1, 0, 0})
    ->Args({2, 1, 0, 0})
    ->Args({1, 1, 0, 0})
    ->Args({8, 1, 40, 0})
    ->Args({4, 1, 40, 0})
    ->Args({8, 1, 0, 1})
    ->Args({4, 1, 0, 1})
    ->Args({1, 1, 0, 1})
    ->Args({8, 1, 40, 1})
    ->Unit(benchmark::kMicrosecond);

// The per-frame solvers on the same frames' lights.
template <typename Solve>
void PerFrame(benchmark::State& state, const Solve& solve) {
  const Scenario& s = Scene();
  const int lights = static_cast<int>(state.range(0));
  std::size_t k = 0;
  for (auto _ : state) {
    const track::TrackFrame& f = s.frames[k++ % s.frames.size()];
    std::vector<Eigen::Vector3d> points;
    std::vector<Eigen::Vector2d> pixels;
    for (int i = 0; i < lights && i < static_cast<int>(f.blobs.size()); ++i) {
      points.push_back(s.layout.landmarks[s.layout.IndexOf(f.blobs[i].light_id)]
                           .position_in_station_mm);
      pixels.push_back(f.blobs[i].pixel_px);
    }
    solve(s.camera, points, pixels);
  }
  state.SetLabel(std::to_string(lights) + " lights");
}

void BM_DockbenchPerFrame(benchmark::State& state) {
  PoseEstimatorOptions o;
  o.pixel_sigma_px = 0.5;
  PerFrame(state, [&](const auto& camera, const auto& points, const auto& pixels) {
    benchmark::DoNotOptimize(EstimatePose(camera, points, pixels, o));
  });
}
BENCHMARK(BM_DockbenchPerFrame)->Arg(8)->Arg(4)->Unit(benchmark::kMicrosecond);

void BM_OpenCvSqpnpPerFrame(benchmark::State& state) {
  PerFrame(state, [](const auto& camera, const auto& points, const auto& pixels) {
    benchmark::DoNotOptimize(peer::SolveOpenCvPnp(camera, points, pixels,
                                                  peer::OpenCvPnpMethod::kSqpnp, false));
  });
}
BENCHMARK(BM_OpenCvSqpnpPerFrame)->Arg(8)->Arg(4)->Unit(benchmark::kMicrosecond);

void BM_OpenCvIppeRefinePerFrame(benchmark::State& state) {
  PerFrame(state, [](const auto& camera, const auto& points, const auto& pixels) {
    benchmark::DoNotOptimize(
        peer::SolveOpenCvPnp(camera, points, pixels, peer::OpenCvPnpMethod::kIppe, true));
  });
}
BENCHMARK(BM_OpenCvIppeRefinePerFrame)->Arg(8)->Arg(4)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace dockbench

BENCHMARK_MAIN();
