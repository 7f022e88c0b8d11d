// Frames per second rendering the paper scene at 512x384 (llvmpipe), with and without 4x MSAA,
// and with each impairment of the renderer on its own (BM_Render/<impairment>) and all of
// scenes/realistic_day.yaml together, and the textured tanker (BM_Render/textured). The frame
// counter reports frames/s; the time per iteration is one frame.
#include <benchmark/benchmark.h>

#include <functional>

#include "sim/scene/scene.h"
#include "sim/scene/scene_renderer.h"

namespace {

void RenderFrames(benchmark::State& state, const std::string& scene_file,
                  const std::vector<std::string>& overrides) {
  mvrp::Scene scene;
  const std::string err = mvrp::LoadScene(scene_file, &scene, overrides);
  if (!err.empty()) {
    state.SkipWithError(err.c_str());
    return;
  }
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

const std::string kPaper = MVRP_SOURCE_DIR "/scenes/paper.yaml";

void BM_Render(benchmark::State& state) {
  RenderFrames(state, kPaper, {"render.msaa_samples=" + std::to_string(state.range(0))});
}
BENCHMARK(BM_Render)->ArgName("msaa")->Arg(0)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

// One impairment at a time on the paper scene (4x MSAA as in paper.yaml).
const std::vector<std::pair<const char*, std::vector<std::string>>> kImpairments = {
    {"haze", {"render.haze.visibility_m=1500"}},
    {"motion_blur", {"render.motion_blur.exposure_s=0.01", "render.motion_blur.samples=3"}},
    {"glare",
     {"render.sun_azimuth_deg=8", "render.sun_elevation_deg=52", "render.glare.veil=0.5",
      "render.glare.sun_radiance=100", "render.glare.flare=0.2"}},
    {"vignetting", {"render.vignetting.strength=0.6"}},
    {"bloom", {"render.bloom.spill=0.6"}},
    {"auto_exposure", {"render.auto_exposure.enabled=true"}},
    {"jpeg", {"render.jpeg_quality=80"}},
    {"rolling_shutter", {"render.rolling_shutter.readout_s=0.03"}},
    {"boom", {"boom.follow=false", "boom.from=[80, -20, 6]", "boom.to=[80, 20, 6]"}},
    {"lights",
     {"render.lights=[{position: [25.1, -12.3, 0.6], color: [0, 1, 0.2]}, {position: [0, 10, "
      "-1.83], color: [1, 0, 0], flash_hz: 1}]"}},
};

[[maybe_unused]] const bool kRegistered = [] {
  for (const auto& [name, overrides] : kImpairments)
    benchmark::RegisterBenchmark(
        (std::string("BM_Render/") + name).c_str(),
        [o = overrides](benchmark::State& s) { RenderFrames(s, kPaper, o); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  benchmark::RegisterBenchmark("BM_Render/realistic_day",
                               [](benchmark::State& s) {
                                 RenderFrames(s, MVRP_SOURCE_DIR "/scenes/realistic_day.yaml", {});
                               })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  // The detailed, textured tanker with PBR shading (scenes/textured_tanker.yaml) without MSAA,
  // and the paper scene's renderer on the same asset with PBR, for the cost of the materials.
  benchmark::RegisterBenchmark("BM_Render/textured",
                               [](benchmark::State& s) {
                                 RenderFrames(s, MVRP_SOURCE_DIR "/scenes/textured_tanker.yaml",
                                              {"render.msaa_samples=0"});
                               })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(
      "BM_Render/pbr_plain_tanker",
      [](benchmark::State& s) {
        RenderFrames(s, kPaper, {"render.msaa_samples=0", "render.shading=pbr"});
      })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  return true;
}();

}  // namespace
