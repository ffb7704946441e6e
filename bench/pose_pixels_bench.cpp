// The C++ loop the Python module's estimate_poses wraps: workflow::PosePixelFrames
// over the frames of a pixels file (`dockbench pose --pixels` without the
// file writing). bench/python_batch.py runs it beside the Python calls on
// the same frames and reports the ratio (docs/python.md).
//
//   ./build/bench/pose_pixels_bench CAMERA LAYOUT PIXELS [benchmark flags]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "dockbench/io/camera_io.h"
#include "dockbench/io/layout_io.h"
#include "dockbench/io/observations_io.h"
#include "dockbench/workflow/pose_pixels.h"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (argc != 4) {
    std::fprintf(stderr,
                 "usage: pose_pixels_bench CAMERA LAYOUT PIXELS [benchmark flags]\n");
    return 2;
  }
  std::string error;
  const auto camera = dockbench::io::ReadCameraFile(argv[1], &error);
  const auto layout =
      camera ? dockbench::io::ReadLayoutFile(argv[2], &error) : std::nullopt;
  const auto frames =
      layout ? dockbench::io::ReadObservationsFile(argv[3], &error) : std::nullopt;
  if (!frames) {
    std::fprintf(stderr, "pose_pixels_bench: %s\n", error.c_str());
    return 2;
  }
  for (const bool covariance : {true, false}) {
    dockbench::workflow::PixelPoseOptions options;
    options.estimator.pixel_sigma_px = 0.5;
    options.estimator.compute_covariance = covariance;
    benchmark::RegisterBenchmark(
        covariance ? "PosePixelFrames/covariance" : "PosePixelFrames/no_covariance",
        [=](benchmark::State& state) {
          std::string e;
          for (auto _ : state) {
            auto records = dockbench::workflow::PosePixelFrames(
                *camera, *layout, *frames, options, "pixels", "layout", &e);
            benchmark::DoNotOptimize(records);
          }
          state.counters["frames"] = static_cast<double>(frames->size());
        })
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
