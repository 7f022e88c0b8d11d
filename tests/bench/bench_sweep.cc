// The main job's speed: the paper scene's `--detectors all` sweep (71 frames, 14 detectors, both
// estimators; no plots, no files), on 1 and 2 threads (`mvrp sweep --jobs N`). The time per
// iteration is one whole sweep; the sweeps counter is sweeps per second.
#include <benchmark/benchmark.h>

#include "sim/pipeline/frame_source.h"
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

// The same 71 frames rendered alone, as the sweep's source pulls them (V channel and CRB, no
// detectors): the floor BM_Sweep is measured against (issue 22: jobs:2 <= 1.3x this).
void BM_RenderAll(benchmark::State& state) {
  mvrp::Scene scene;
  std::string err = mvrp::LoadScene(MVRP_SOURCE_DIR "/scenes/paper.yaml", &scene);
  if (!err.empty()) {
    state.SkipWithError(err.c_str());
    return;
  }
  for (auto _ : state) {
    auto source = mvrp::RenderedSource::Create(scene, {}, &err);
    if (!source) {
      state.SkipWithError(err.c_str());
      return;
    }
    mvrp::SourceFrame f;
    while (source->Next(&f, &err)) benchmark::DoNotOptimize(f.v.data);
  }
}
BENCHMARK(BM_RenderAll)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace
