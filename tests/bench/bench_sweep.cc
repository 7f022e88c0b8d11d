// The main job's speed: the paper scene's `--detectors all` sweep (71 frames, 14 detectors, both
// estimators; no plots, no files), on 1 and 2 threads (`mvrp sweep --jobs N`). The time per
// iteration is one whole sweep; the sweeps counter is sweeps per second.
#include <benchmark/benchmark.h>

#include "sim/pipeline/sweep.h"
#include "sim/scene/scene.h"

namespace {

void BM_Sweep(benchmark::State& state) {
  mvrp::Scene scene;
  std::string err = mvrp::LoadScene(MVRP_SOURCE_DIR "/scenes/paper.yaml", &scene);
  mvrp::SweepConfig config;
  if (err.empty()) err = mvrp::ParseDetectorList("all", &config.detectors);
  if (!err.empty()) {
    state.SkipWithError(err.c_str());
    return;
  }
  config.jobs = static_cast<int>(state.range(0));
  mvrp::SweepResult result;
  for (auto _ : state) {
    err = mvrp::RunSweep(scene, config, &result);
    if (!err.empty()) state.SkipWithError(err.c_str());
    benchmark::DoNotOptimize(result.rows.data());
  }
  state.counters["sweeps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep)
    ->ArgName("jobs")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);

}  // namespace
