// Wall time of the bundled ground study (8 cases x 3 levels x 1000 trials)
// with dockbench's solver and, in the same run, OpenCV's, on 1 and 2 threads.
//
//   ./build/bench/groundtest_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include "dockbench/groundtest/runner.h"
#include "dockbench/groundtest/study.h"

namespace {

void Study(benchmark::State& state, dockbench::groundtest::StudySolver solver,
           bool refine_lm) {
  std::string error;
  auto study = dockbench::groundtest::ReadStudyFile(
      std::string(DOCKBENCH_FIXTURES_DIR) + "/groundtest/paper_cases.yaml", &error);
  if (!study) {
    state.SkipWithError(error.c_str());
    return;
  }
  study->settings.solver = solver;
  study->settings.opencv_refine_lm = refine_lm;
  dockbench::groundtest::GroundRunOptions options;
  options.threads = static_cast<int>(state.range(0));
  double sink = 0.0;
  for (auto _ : state) {
    const auto result = dockbench::groundtest::RunGroundStudy(*study, options);
    sink += result.levels[0].paper.orientation_deg;
  }
  benchmark::DoNotOptimize(sink);
  state.counters["trials"] = 8 * 3 * study->settings.trials;
}

}  // namespace

BENCHMARK_CAPTURE(Study, dockbench_rpnp_refine,
                  dockbench::groundtest::StudySolver::kRpnpRefine, false)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Study, dockbench_rpnp, dockbench::groundtest::StudySolver::kRpnp, false)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Study, opencv_ippe_refine_lm,
                  dockbench::groundtest::StudySolver::kOpenCvIppe, true)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Study, opencv_sqpnp, dockbench::groundtest::StudySolver::kOpenCvSqpnp,
                  false)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Study, opencv_iterative,
                  dockbench::groundtest::StudySolver::kOpenCvIterative, false)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
