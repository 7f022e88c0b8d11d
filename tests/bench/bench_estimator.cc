// One frame of the MVRP estimator (paper §4): 7 beacons (Table 1) at the pre-contact pose with
// 0.5 px noise plus 20 seeded distractor points, start perturbed slightly from the truth; with the
// integrity check (estimator/integrity.h) at sigma_px = 0.5.
// Target: under 1 ms on one core.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "estimator/mvrp.h"

namespace {

std::vector<Eigen::Vector3d> Beacons() {
  return {{0, 15.79, -1.83},   {2.69, 6.75, 0.11},   {-2.69, 6.75, 0.11},   {16.12, -6.98, -0.94},
          {6.2, -4.33, -2.48}, {-6.2, -4.33, -2.48}, {-16.12, -6.98, -0.94}};
}

void BM_Estimate(benchmark::State& state) {
  const mvrp::Intrinsics K = mvrp::Intrinsics::FromHorizontalFov(512, 384, 55);
  const double pitch_deg = 38.0;
  const auto beacons = Beacons();
  const mvrp::Pose truth{0, 80, 60, 0, 0, 0};
  const mvrp::Pose start{0.3, 79.7, 60.3, 0.3, -0.3, 0.3};

  std::mt19937 rng(2024);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::uniform_real_distribution<double> u(0, K.width - 1), v(0, K.height - 1);
  const Eigen::Matrix4d camera_from_tanker = mvrp::CameraFromTanker(truth, pitch_deg);
  std::vector<Eigen::Vector2d> extracted;
  for (const auto& b : beacons) {
    extracted.push_back(mvrp::Project(K, camera_from_tanker, b).uv +
                        Eigen::Vector2d(noise(rng), noise(rng)));
  }
  for (int i = 0; i < 20; ++i) extracted.emplace_back(u(rng), v(rng));

  mvrp::MvrpOptions options;
  options.sigma_px = 0.5;  // the noise added above (the integrity check's nominal sigma)
  options.monitor.fault_pl_resolve = state.range(0) != 0;  // 1: re-solved single-fault levels
  const mvrp::MvrpEstimator estimator(K, pitch_deg, beacons, options);
  int iterations = 0, pairs = 0, ok = 0;
  for (auto _ : state) {
    const mvrp::FrameEstimate f = estimator.Estimate(extracted, start);
    benchmark::DoNotOptimize(f.pose);
    iterations = f.iterations;
    pairs = static_cast<int>(f.pairs.size());
    ok = f.status == mvrp::FrameStatus::kOk;
  }
  state.counters["outer_iterations"] = iterations;
  state.counters["pairs"] = pairs;
  state.counters["ok"] = ok;
}
// resolve:0 the linearised single-fault protection levels (the default), resolve:1 re-solved.
BENCHMARK(BM_Estimate)->ArgName("resolve")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
