// Acquisition (estimator/acquisition.h), the search and the estimator from its best hypothesis,
// one frame per iteration, one core:
//   BM_Acquire/method/distractors  the 7 paper beacons at (2, 60, 40, 3, -2, 4) with 0.3 px noise
//                                  plus 0, 10 or 30 seeded random points, shuffled (no ranking);
//   BM_AcquireRendered/method/case frame 0 of scenes/paper.yaml through `harris` (case 0) and of
//                                  scenes/textured_tanker.yaml through `fast` (case 1), the
//                                  detector's real points ranked as the chain ranks them.
// method 0 guided, 1 exhaustive (budget 2e7 P3P calls). The median of repetitions:
//   build/tests/mvrp_bench --benchmark_filter=Acquire --benchmark_repetitions=5 \
//     --benchmark_report_aggregates_only=true Counters: ok (the estimate's status),
// pos_error_m, hypotheses (P3P calls), points.
// Targets (issue 19): guided median <= 1 ms with 10 distractors, <= 5 ms with 30, <= 5 ms on the
// paper harris frame, <= 20 ms on the textured fast frame.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <random>
#include <vector>

#include "estimator/acquisition.h"
#include "sim/pipeline/detector_chain.h"
#include "sim/pipeline/frame_source.h"
#include "sim/scene/scene.h"
#include "vision/detector.h"

namespace {

std::vector<Eigen::Vector3d> Beacons() {
  return {{0, 15.79, -1.83},   {2.69, 6.75, 0.11},   {-2.69, 6.75, 0.11},   {16.12, -6.98, -0.94},
          {6.2, -4.33, -2.48}, {-6.2, -4.33, -2.48}, {-16.12, -6.98, -0.94}};
}

mvrp::AcquisitionOptions Method(int method) {
  mvrp::AcquisitionOptions o;
  if (method == 1) {
    o.method = mvrp::AcquisitionMethod::kExhaustive;
    o.max_hypotheses = 20000000;
  }
  return o;
}

void Run(benchmark::State& state, const mvrp::Intrinsics& K, double pitch,
         const std::vector<Eigen::Vector3d>& beacons, const std::vector<Eigen::Vector2d>& pts,
         const std::vector<double>& scores, double sigma_px, const mvrp::Pose& truth) {
  mvrp::MvrpOptions mo;
  mo.sigma_px = sigma_px;
  const mvrp::MvrpEstimator estimator(K, pitch, beacons, mo);
  mvrp::Acquirer acquirer(K, pitch, beacons, Method(static_cast<int>(state.range(0))));
  mvrp::AcquiredEstimate a;
  for (auto _ : state) {
    a = acquirer.Acquire(estimator, pts, scores, nullptr);
    benchmark::DoNotOptimize(a.estimate.pose);
  }
  state.counters["ok"] = a.estimate.status == mvrp::FrameStatus::kOk;
  state.counters["pos_error_m"] =
      a.search.found ? mvrp::PoseDifference(a.estimate.pose, truth).head<3>().norm() : -1;
  state.counters["hypotheses"] = a.search.hypotheses;
  state.counters["triples"] = a.search.triples;
  state.counters["refined"] = a.search.refined;
  state.counters["points"] = static_cast<double>(pts.size());
}

void BM_Acquire(benchmark::State& state) {
  const mvrp::Intrinsics K = mvrp::Intrinsics::FromHorizontalFov(512, 384, 55);
  const double pitch = 38.0;
  const auto beacons = Beacons();
  const mvrp::Pose truth{2, 60, 40, 3, -2, 4};
  std::mt19937 rng(2026);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::uniform_real_distribution<double> u(0, K.width - 1), v(0, K.height - 1);
  const Eigen::Matrix4d M = mvrp::CameraFromTanker(truth, pitch);
  std::vector<Eigen::Vector2d> pts;
  for (const auto& b : beacons)
    pts.push_back(mvrp::Project(K, M, b).uv + Eigen::Vector2d(noise(rng), noise(rng)));
  for (int i = 0; i < state.range(1); ++i) pts.emplace_back(u(rng), v(rng));
  std::shuffle(pts.begin(), pts.end(), rng);
  Run(state, K, pitch, beacons, pts, {}, 0.3, truth);
}
BENCHMARK(BM_Acquire)
    ->ArgNames({"method", "distractors"})
    ->Args({0, 0})
    ->Args({0, 10})
    ->Args({0, 30})
    ->Args({1, 0})
    ->Args({1, 10})
    ->Args({1, 30})
    ->Unit(benchmark::kMillisecond);

void BM_AcquireRendered(benchmark::State& state) {
  const bool textured = state.range(1) == 1;
  mvrp::Scene scene;
  std::string err =
      mvrp::LoadScene(std::string(MVRP_SOURCE_DIR) +
                          (textured ? "/scenes/textured_tanker.yaml" : "/scenes/paper.yaml"),
                      &scene);
  mvrp::RenderedSourceOptions so;
  so.frames = {0};
  std::unique_ptr<mvrp::RenderedSource> source;
  if (err.empty()) source = mvrp::RenderedSource::Create(scene, so, &err);
  mvrp::SourceFrame frame;
  if (err.empty() && !source->Next(&frame, &err) && err.empty()) err = "no frame";
  const std::string name = textured ? "fast" : "harris";
  std::unique_ptr<mvrp::Detector> detector;
  if (err.empty()) detector = mvrp::CreateDetector(name, {}, &err, nullptr);
  if (!err.empty()) {
    state.SkipWithError(err.c_str());
    return;
  }
  std::vector<mvrp::FeaturePoint> fp;
  detector->Detect(frame.v, &fp);
  std::vector<Eigen::Vector2d> pts;
  for (const auto& p : fp) pts.emplace_back(p.pt.x, p.pt.y);
  std::vector<double> scores;
  mvrp::LightScores(frame.v, fp, &scores);
  Run(state, scene.intrinsics, scene.pitch_deg, scene.beacons, pts, scores,
      detector->nominal_sigma_px(), frame.truth_pose);
}
BENCHMARK(BM_AcquireRendered)
    ->ArgNames({"method", "textured_fast"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
