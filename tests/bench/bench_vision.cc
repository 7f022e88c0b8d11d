// BM_Detect/<name>: every registered detector (vision/detector.h) with its default options on the
// same 512×384 V image of the paper scene (tests/data/paper_v_000.png; the environment variable
// MVRP_BENCH_V_IMAGE may name another grayscale image). Single thread, buffers reused across
// iterations, as in the harness's frame loop. Issue targets (reported, not asserted): `fast` no
// slower than `fast9-cv`, `harris` within 1.5× of `harris-cv`, `susan` within 3× of `fast9-cv`.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "vision/detector.h"

namespace {

const cv::Mat& BenchImage() {
  static const cv::Mat image = [] {
    const char* env = std::getenv("MVRP_BENCH_V_IMAGE");
    const std::string path =
        env && *env ? std::string(env) : std::string(MVRP_SOURCE_DIR "/tests/data/paper_v_000.png");
    return cv::imread(path, cv::IMREAD_GRAYSCALE);
  }();
  return image;
}

void BM_Detect(benchmark::State& state, const std::string& name) {
  cv::setNumThreads(1);
  const cv::Mat& v = BenchImage();
  if (v.empty()) {
    state.SkipWithError("tests/data/paper_v_000.png is missing");
    return;
  }
  std::string error, bad_key;
  std::unique_ptr<mvrp::Detector> detector = mvrp::CreateDetector(name, {}, &error, &bad_key);
  if (!detector) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::vector<mvrp::FeaturePoint> points;
  for (auto _ : state) {
    detector->Detect(v, &points);
    benchmark::DoNotOptimize(points.data());
  }
  state.counters["points"] = static_cast<double>(points.size());
}

const bool kRegistered = [] {
  for (const std::string& name : mvrp::DetectorNames())
    benchmark::RegisterBenchmark(("BM_Detect/" + name).c_str(), BM_Detect, name)
        ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace
