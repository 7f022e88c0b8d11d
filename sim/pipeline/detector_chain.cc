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

// Undistorts the points to the pinhole K and carries each covariance through the undistortion's
// Jacobian (central differences of 0.5 px).
void UndistortWithCovariances(const Calibration& c, std::vector<Eigen::Vector2d>* points,
                              std::vector<Eigen::Matrix2d>* cov) {
  constexpr double h = 0.5;
  std::vector<Eigen::Vector2d> probe;
  probe.reserve(points->size() * 4);
  for (const auto& p : *points)
    for (const Eigen::Vector2d d : {Eigen::Vector2d(h, 0), Eigen::Vector2d(-h, 0),
                                    Eigen::Vector2d(0, h), Eigen::Vector2d(0, -h)})
      probe.push_back(p + d);
  UndistortToPinhole(c, points);
  UndistortToPinhole(c, &probe);
  for (size_t i = 0; i < points->size() && i < cov->size(); ++i) {
    Eigen::Matrix2d J;
    J.col(0) = (probe[4 * i] - probe[4 * i + 1]) / (2 * h);
    J.col(1) = (probe[4 * i + 2] - probe[4 * i + 3]) / (2 * h);
    if (J.allFinite()) (*cov)[i] = J * (*cov)[i] * J.transpose();
  }
}

}  // namespace

Pose PriorPose(const Scene& scene, const Pose& truth) {
  std::mt19937_64 rng(scene.prior.seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, 6, 1> v = truth.Vector();
  for (int i = 0; i < 6; ++i) v[i] += scene.prior.sigma[i] * n(rng);
  return Pose::FromVector(v);
}

void LightScores(const cv::Mat& v, const std::vector<FeaturePoint>& points,
                 std::vector<double>* scores) {
  scores->clear();
  if (v.type() != CV_8UC1) return;
  const int n = static_cast<int>(points.size());
  for (int i = 0; i < n; ++i) {
    const int x = static_cast<int>(std::lround(points[i].pt.x));
    const int y = static_cast<int>(std::lround(points[i].pt.y));
    int peak = 0;
    for (int yy = std::max(0, y - 1); yy <= std::min(v.rows - 1, y + 1); ++yy)
      for (int xx = std::max(0, x - 1); xx <= std::min(v.cols - 1, x + 1); ++xx)
        peak = std::max(peak, static_cast<int>(v.at<unsigned char>(yy, xx)));
    scores->push_back(peak + 1.0 - static_cast<double>(i) / n);  // brightness, then the order
  }
}

std::optional<Pose> StartPose(const Scene& scene, const Pose& truth) {
  if (scene.prior.source == PriorSource::kNone) return std::nullopt;
  return PriorPose(scene, truth);
}

struct DetectorChain::Impl {
  const Calibration* undistort = nullptr;  // CreateRecorded
  const Scene* scene = nullptr;
  MvrpOptions options;
  std::unique_ptr<MvrpEstimator> estimator;
  std::unique_ptr<Detector> detector;  // null for the oracles
  Pose next_initial;
  bool has_start = true;         // next_initial exists (a prior, or a usable estimate)
  int frames_since_trusted = 1;  // frames since next_initial was estimated
  std::vector<FeaturePoint> points;
  bool external = false;  // CreateExternal
  // Acquisition (null when off).
  std::unique_ptr<Acquirer> acquirer;
  std::optional<AttitudePrior> ins;  // the prior's attitude, for the first frame only
  bool locked = false;
  int unusable_run = 0;        // frames in a row without a usable result
  std::vector<double> scores;  // per extracted point (empty: given order)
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
                                                     const std::optional<Pose>& prior,
                                                     std::string* error) {
  std::unique_ptr<DetectorChain> c(new DetectorChain);
  c->name_ = name;
  c->impl_ = std::make_unique<Impl>();
  Impl& m = *c->impl_;
  m.scene = &scene;
  m.options = EstimatorOptions(scene);
  m.options.sigma_px = name == kOracle ? kOracleSigmaPx : kOracleIntSigmaPx;
  m.has_start = prior.has_value();
  if (prior) m.next_initial = *prior;
  if (scene.acquisition.enabled) {
    std::string err;
    m.acquirer = std::make_unique<Acquirer>(scene.intrinsics, scene.pitch_deg, scene.beacons,
                                            scene.acquisition, &err);
    if (!err.empty()) {
      *error = err;
      return nullptr;
    }
    if (prior) {
      AttitudePrior a;
      a.psi = prior->psi;
      a.theta = prior->theta;
      a.phi = prior->phi;
      for (int i = 0; i < 3; ++i) a.sigma_deg[i] = scene.prior.sigma[3 + i];
      m.ins = a;
    }
  }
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
                                                             const std::optional<Pose>& prior) {
  std::string err;
  auto c = Create(scene, kOracle, prior, &err);  // the oracles have no detector
  if (!c) return nullptr;  // acquisition refused the layout (checked on load already)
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
                                                             const std::optional<Pose>& prior,
                                                             const Calibration* calibration,
                                                             std::string* error) {
  auto detector = SceneDetector(scene, name, error);
  if (!detector) return nullptr;
  auto c = CreateExternal(scene, name, prior);
  if (!c) {
    *error = "acquisition refused the scene (its beacons or options)";
    return nullptr;
  }
  c->impl_->detector = std::move(detector);
  c->impl_->undistort = calibration;
  return c;
}

const ChainFrame& DetectorChain::StepPoints(const std::vector<Eigen::Vector2d>& points,
                                            const std::vector<BeaconTruth>& truth, double t_fe_ms) {
  frame_.extracted = points;
  frame_.point_cov.clear();
  frame_.features.clear();
  frame_.noise_dn = 0;
  frame_.t_fe_ms = t_fe_ms;
  impl_->scores.clear();
  return Estimate(truth);
}

const ChainFrame& DetectorChain::Step(const SourceFrame& in) { return Step(in, nullptr, 0); }

std::string DetectorChain::SharedBaseKey() const {
  return impl_->detector ? mvrp::SharedBaseKey(*impl_->detector) : "";
}

Detector* DetectorChain::SharedBaseDetector() {
  return impl_->detector ? SharedBase(*impl_->detector) : nullptr;
}

const ChainFrame& DetectorChain::Step(const SourceFrame& in,
                                      const std::vector<FeaturePoint>* base_points,
                                      double base_ms) {
  static const std::vector<Eigen::Vector2d> kNone;
  if (!in.bad.empty()) return StepPoints(kNone, in.truth);  // carried forward as a lost frame
  if (in.has_points) {
    frame_.extracted = in.points;
    frame_.point_cov = in.point_cov;  // given sigmas, or none
    frame_.features.clear();
    frame_.noise_dn = 0;
    frame_.t_fe_ms = 0;
    impl_->scores.clear();
    return Estimate(in.truth);
  }
  Extract(in.v, in.noise_dn, in.truth, base_points, base_ms);
  return Estimate(in.truth);
}

void DetectorChain::Extract(const cv::Mat& v, double noise_dn,
                            const std::vector<BeaconTruth>& truth,
                            const std::vector<FeaturePoint>* base_points, double base_ms) {
  Impl& m = *impl_;
  ChainFrame& f = frame_;
  f.extracted.clear();
  f.point_cov.clear();
  f.features.clear();
  f.noise_dn = 0;
  f.t_fe_ms = 0;
  m.scores.clear();
  if (m.detector) {
    const auto t0 = Clock::now();
    f.noise_dn = noise_dn >= 0 ? noise_dn : ImageNoiseDn(v);
    m.detector->Extract(v, f.noise_dn, &m.points, base_points);
    f.features = m.points;
    for (const auto& p : m.points) {
      f.extracted.emplace_back(p.pt.x, p.pt.y);
      Eigen::Matrix2d c;
      c << p.cov_uu, p.cov_uv, p.cov_uv, p.cov_vv;
      f.point_cov.push_back(c);
    }
    if (m.undistort) UndistortWithCovariances(*m.undistort, &f.extracted, &f.point_cov);
    f.t_fe_ms = Ms(Clock::now() - t0) + (base_points ? base_ms : 0.0);
    if (m.acquirer) LightScores(v, m.points, &m.scores);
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
  f.initial = m.has_start ? m.next_initial : Pose();
  f.has_estimate = m.has_start;
  f.acquisition_ran = f.acquired = f.acq_budget_spent = false;
  f.acq_hypotheses = 0;
  f.t_acq_ms = 0;
  const PointCovariances* cov = f.point_cov.empty() ? nullptr : &f.point_cov;
  if (m.has_start) {
    f.mvrp = m.estimator->Estimate(f.extracted, f.initial, m.frames_since_trusted, cov);
  } else {
    f.mvrp = FrameEstimate();
    f.mvrp.pose = f.initial;
  }
  MaybeAcquire();
  f.pnp = SolvePnpEstimate(m.scene->intrinsics, m.scene->pitch_deg, m.scene->beacons, f.extracted,
                           f.mvrp.pairs, f.initial, m.options,
                           f.acquired ? 1 : m.frames_since_trusted, cov);
  if (UsableAsInitialValue(f.mvrp.status)) {
    m.next_initial = f.mvrp.pose;
    m.has_start = true;
    m.frames_since_trusted = 1;
    m.unusable_run = 0;
    if (f.mvrp.status == FrameStatus::kOk) m.locked = true;
  } else {
    ++m.frames_since_trusted;  // the initial value is carried forward; the truth moves on
    if (++m.unusable_run >= m.scene->acquisition.after_frames) m.locked = false;
  }
  m.ins.reset();  // the INS attitude is the first frame's prior only
  return f;
}

void DetectorChain::MaybeAcquire() {
  Impl& m = *impl_;
  ChainFrame& f = frame_;
  if (!m.acquirer) return;
  const FrameStatus tracked = f.mvrp.status;
  const bool usable = m.has_start && UsableAsInitialValue(tracked);
  const bool run = !m.has_start || (!m.locked && tracked != FrameStatus::kOk) ||
                   (m.locked && !usable && m.unusable_run + 1 >= m.scene->acquisition.after_frames);
  if (!run) return;
  const PointCovariances* cov = f.point_cov.empty() ? nullptr : &f.point_cov;
  AcquiredEstimate a =
      m.acquirer->Acquire(*m.estimator, f.extracted, m.scores, m.ins ? &*m.ins : nullptr, cov);
  if (m.ins && !UsableAsInitialValue(a.estimate.status) &&
      a.estimate.status != FrameStatus::kAmbiguous) {
    // The INS attitude may be what is wrong (a 4-sigma error): the envelope alone, once more.
    const AcquiredEstimate again =
        m.acquirer->Acquire(*m.estimator, f.extracted, m.scores, nullptr, cov);
    const int hypotheses = a.search.hypotheses + again.search.hypotheses;
    const double t_ms = a.t_ms + again.t_ms;
    const bool spent = a.search.budget_spent || again.search.budget_spent;
    a = again;
    a.search.hypotheses = hypotheses;
    a.search.budget_spent = spent;
    a.t_ms = t_ms;
  }
  f.acquisition_ran = true;
  f.acq_hypotheses = a.search.hypotheses;
  f.acq_budget_spent = a.search.budget_spent;
  f.t_acq_ms = a.t_ms;
  const FrameStatus got = a.estimate.status;
  const bool take = !m.has_start || (got == FrameStatus::kOk && tracked != FrameStatus::kOk) ||
                    (UsableAsInitialValue(got) && !usable) ||
                    (got == FrameStatus::kAmbiguous && !usable);
  if (!take) return;
  // `acquired`: the estimate is acquisition's and passed its rules (usable). Without a start, a
  // search that found nothing acceptable leaves no estimate at all (its status is reported).
  f.acquired = a.search.found && UsableAsInitialValue(got);
  f.has_estimate = m.has_start || f.acquired;
  if (a.search.found) {
    f.mvrp = a.estimate;
    f.initial = a.search.pose;
  }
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
