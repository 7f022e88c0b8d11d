#include "sim/pipeline/detector_chain.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include "sim/pipeline/frame_source.h"
#include "vision/detector.h"

namespace mvrp {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

const char* kOracle = "oracle";
const char* kOracleInt = "oracle-int";
// The oracles' nominal pixel noise: exact projections (tiny, not zero: the test divides by it) and
// whole-pixel rounding (uniform on a pixel: 1/sqrt(12) px per axis).
constexpr double kOracleSigmaPx = 0.01;
const double kOracleIntSigmaPx = 1.0 / std::sqrt(12.0);

}  // namespace

Pose PriorPose(const Scene& scene, const Pose& truth) {
  std::mt19937_64 rng(scene.prior.seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, 6, 1> v = truth.Vector();
  for (int i = 0; i < 6; ++i) v[i] += scene.prior.sigma[i] * n(rng);
  return Pose::FromVector(v);
}

struct DetectorChain::Impl {
  const Calibration* undistort = nullptr;  // CreateRecorded
  const Scene* scene = nullptr;
  MvrpOptions options;
  std::unique_ptr<MvrpEstimator> estimator;
  std::unique_ptr<Detector> detector;  // null for the oracles
  Pose next_initial;
  int frames_since_trusted = 1;  // frames since next_initial was estimated
  std::vector<FeaturePoint> points;
  bool external = false;  // CreateExternal
};

namespace {

// The registered detector `name` with the scene's parameters; nullptr and "detector NAME: KEY: ..."
// when they are invalid.
std::unique_ptr<Detector> SceneDetector(const Scene& scene, const std::string& name,
                                        std::string* error) {
  std::string err, bad_key;
  auto detector = CreateDetector(name, DetectorParamsFor(scene, name), &err, &bad_key);
  if (!detector) *error = "detector " + name + ": " + (bad_key.empty() ? "" : bad_key + ": ") + err;
  return detector;
}

}  // namespace

DetectorChain::~DetectorChain() = default;

double DetectorChain::sigma_px() const { return impl_->options.sigma_px; }

std::unique_ptr<DetectorChain> DetectorChain::Create(const Scene& scene, const std::string& name,
                                                     const Pose& prior, std::string* error) {
  std::unique_ptr<DetectorChain> c(new DetectorChain);
  c->name_ = name;
  c->impl_ = std::make_unique<Impl>();
  Impl& m = *c->impl_;
  m.scene = &scene;
  m.options = EstimatorOptions(scene);
  m.options.sigma_px = name == kOracle ? kOracleSigmaPx : kOracleIntSigmaPx;
  m.next_initial = prior;
  if (name != kOracle && name != kOracleInt) {
    m.detector = SceneDetector(scene, name, error);
    if (!m.detector) return nullptr;
    m.options.sigma_px = m.detector->nominal_sigma_px();
  }
  m.estimator =
      std::make_unique<MvrpEstimator>(scene.intrinsics, scene.pitch_deg, scene.beacons, m.options);
  return c;
}

std::unique_ptr<DetectorChain> DetectorChain::CreateExternal(const Scene& scene,
                                                             const std::string& name,
                                                             const Pose& prior) {
  std::string err;
  auto c = Create(scene, kOracle, prior, &err);  // the oracles have no detector
  c->name_ = name;
  Impl& m = *c->impl_;
  m.external = true;
  // The nominal pixel noise: the scene's detectors.NAME.sigma_px, else the registry's default by
  // name (a built-in detector's, or 1 px for a name the registry does not know).
  const ParamMap params = DetectorParamsFor(scene, name);
  const auto it = params.find("sigma_px");
  m.options.sigma_px = it != params.end() ? it->second : DefaultSigmaPx(name);
  m.estimator =
      std::make_unique<MvrpEstimator>(scene.intrinsics, scene.pitch_deg, scene.beacons, m.options);
  return c;
}

std::unique_ptr<DetectorChain> DetectorChain::CreateRecorded(const Scene& scene,
                                                             const std::string& name,
                                                             const Pose& prior,
                                                             const Calibration* calibration,
                                                             std::string* error) {
  auto detector = SceneDetector(scene, name, error);
  if (!detector) return nullptr;
  auto c = CreateExternal(scene, name, prior);
  c->impl_->detector = std::move(detector);
  c->impl_->undistort = calibration;
  return c;
}

const ChainFrame& DetectorChain::StepPoints(const std::vector<Eigen::Vector2d>& points,
                                            const std::vector<BeaconTruth>& truth, double t_fe_ms) {
  frame_.extracted = points;
  frame_.t_fe_ms = t_fe_ms;
  return Estimate(truth);
}

const ChainFrame& DetectorChain::Step(const SourceFrame& in) {
  static const std::vector<Eigen::Vector2d> kNone;
  if (!in.bad.empty()) return StepPoints(kNone, in.truth);  // carried forward as a lost frame
  if (in.has_points) return StepPoints(in.points, in.truth);
  Extract(in.v, in.truth);
  return Estimate(in.truth);
}

void DetectorChain::Extract(const cv::Mat& v, const std::vector<BeaconTruth>& truth) {
  Impl& m = *impl_;
  ChainFrame& f = frame_;
  f.extracted.clear();
  f.t_fe_ms = 0;
  if (m.detector) {
    const auto t0 = Clock::now();
    m.detector->Detect(v, &m.points);
    for (const auto& p : m.points) f.extracted.emplace_back(p.pt.x, p.pt.y);
    if (m.undistort) UndistortToPinhole(*m.undistort, &f.extracted);
    f.t_fe_ms = Ms(Clock::now() - t0);
  } else if (!m.external) {
    for (const auto& t : truth)
      if (t.visible)
        f.extracted.push_back(
            name_ == kOracle ? t.uv : Eigen::Vector2d(std::round(t.uv.x()), std::round(t.uv.y())));
  }
}

const ChainFrame& DetectorChain::Estimate(const std::vector<BeaconTruth>& truth) {
  Impl& m = *impl_;
  ChainFrame& f = frame_;
  // N_miss: visible beacons with no extracted point within T1 of their truth projection.
  f.n_visible = 0;
  f.n_miss = 0;
  for (const auto& t : truth) {
    if (!t.visible) continue;
    ++f.n_visible;
    bool found = false;
    for (const auto& e : f.extracted)
      if ((e - t.uv).norm() <= m.options.t1_px) {
        found = true;
        break;
      }
    f.n_miss += !found;
  }
  f.initial = m.next_initial;
  f.mvrp = m.estimator->Estimate(f.extracted, f.initial, m.frames_since_trusted);
  f.pnp = SolvePnpEstimate(m.scene->intrinsics, m.scene->pitch_deg, m.scene->beacons, f.extracted,
                           f.mvrp.pairs, f.initial, m.options, m.frames_since_trusted);
  if (UsableAsInitialValue(f.mvrp.status)) {
    m.next_initial = f.mvrp.pose;
    m.frames_since_trusted = 1;
  } else {
    ++m.frames_since_trusted;  // the initial value is carried forward; the truth moves on
  }
  return f;
}

std::vector<std::string> AllDetectorNames() {
  std::vector<std::string> names = DetectorNames();
  // The paper's three first, in the paper's order, then the rest as registered.
  std::vector<std::string> out = {"harris", "susan", "fast"};
  for (const auto& n : names)
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  out.push_back(kOracle);
  out.push_back(kOracleInt);
  return out;
}

std::string ParseDetectorList(const std::string& text, std::vector<std::string>* names) {
  names->clear();
  if (text == "all") {
    *names = AllDetectorNames();
    return "";
  }
  const auto known = AllDetectorNames();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    if (std::find(known.begin(), known.end(), item) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      return "--detectors: unknown detector '" + item + "' (known: " + list + ", or all)";
    }
    if (std::find(names->begin(), names->end(), item) == names->end()) names->push_back(item);
  }
  if (names->empty()) return "--detectors: expected a comma-separated list of detectors or all";
  return "";
}

}  // namespace mvrp
