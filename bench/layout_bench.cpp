// Wall time of `layout check` on the paper's ring over a 15 x 12 x 6
// envelope grid with 200 Monte-Carlo trials per cell (and the attitude-prior
// rerun of each trial), on 2 threads.
#include <benchmark/benchmark.h>

#include "dockbench/layout/check.h"
#include "dockbench/pose/camera.h"
#include "dockbench/pose/layout.h"

namespace {

void PaperRingEnvelope(benchmark::State& state) {
  dockbench::layout::Envelope e;
  for (int i = 0; i < 15; ++i) e.distances_m.push_back(1.0 + i);
  for (int i = 0; i < 12; ++i) e.bearings_deg.push_back(-33.0 + 6.0 * i);
  for (int i = 0; i < 6; ++i) e.elevations_deg.push_back(-15.0 + 6.0 * i);
  e.trials_per_cell = 200;
  e.pointing_jitter_deg = 2.0;
  e.attitude_prior_sigma_deg = state.range(1) ? std::optional<double>(1.0) : std::nullopt;
  e.water = {{"clear", 0.05}};
  const auto camera = dockbench::MakePinholeCamera(1000.0, 1280, 960);
  const auto layout = dockbench::MakePaperStationLayout();
  dockbench::layout::LayoutCheckOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const auto r = dockbench::layout::RunLayoutCheck(layout, camera, e, options);
    benchmark::DoNotOptimize(r.cells.size());
  }
  state.counters["cells"] = e.NumCells();
  state.counters["trials"] = e.NumCells() * e.trials_per_cell;
}

}  // namespace

BENCHMARK(PaperRingEnvelope)
    ->Args({2, 0})
    ->Args({2, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

BENCHMARK_MAIN();
