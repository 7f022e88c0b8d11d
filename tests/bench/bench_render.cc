// Frames per second rendering the paper scene at 512x384 (llvmpipe), with and without 4x MSAA.
// The frame counter reports frames/s; the time per iteration is one frame.
#include <benchmark/benchmark.h>

#include "sim/scene.h"
#include "sim/scene_renderer.h"

namespace {

void BM_Render(benchmark::State& state) {
  mvrp::Scene scene;
  const std::string err = mvrp::LoadScene(MVRP_SOURCE_DIR "/scenes/paper.yaml", &scene);
  if (!err.empty()) {
    state.SkipWithError(err.c_str());
    return;
  }
  scene.render.msaa_samples = static_cast<int>(state.range(0));
  std::string e;
  auto r = mvrp::SceneRenderer::Create(scene, &e);
  if (!r) {
    state.SkipWithError(e.c_str());
    return;
  }
  mvrp::RenderedFrame frame;
  size_t k = 0;
  for (auto _ : state) {
    r->Render(static_cast<int>(k), scene.trajectory[k], &frame);
    benchmark::DoNotOptimize(frame.rgb.data);
    k = (k + 1) % scene.trajectory.size();
  }
  state.counters["frames"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Render)->ArgName("msaa")->Arg(0)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
