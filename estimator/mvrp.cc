#include "estimator/mvrp.h"

#include "estimator/declared_options.h"
#include "util/options.h"

#include <algorithm>

#include <chrono>
#include <cmath>
#include <sstream>
#include <type_traits>
#include <utility>

#include "estimator/lm_pose.h"
#include "estimator/pnp.h"

namespace mvrp {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Largest parameter change, metres and radians.
double PoseChange(const Pose& a, const Pose& b) {
  return (a.Params() - b.Params()).cwiseAbs().maxCoeff();
}

Pose WrapAngles(Pose p) {
  p.psi = WrapDegrees(p.psi);
  p.theta = WrapDegrees(p.theta);
  p.phi = WrapDegrees(p.phi);
  return p;
}

// The divergence rules of mvrp.h (the pose is the solver's, rms at that pose).
// The position bound grows with the frames the initial value has been carried over (the receiver
// keeps closing in); the attitude bound does not (the relative attitude barely changes in an
// approach, and a larger one let wrong-correspondence minima through in the sweep).
bool Diverged(const Pose& result, const Pose& initial, double rms, const MvrpOptions& o,
              int frames_since_trusted) {
  if (!std::isfinite(rms) || rms > o.diverged_rms_px) return true;
  // Capped: after many lost frames the bound would otherwise switch the check off.
  constexpr int kMaxStepScale = 5;
  const double scale = std::clamp(frames_since_trusted, 1, kMaxStepScale);
  const Eigen::Matrix<double, 6, 1> step = PoseDifference(result, initial);
  if (!(step.head<3>().norm() <= o.diverged_step_m * scale)) return true;
  for (int i = 3; i < 6; ++i)
    if (!(std::abs(step[i]) <= o.diverged_step_deg)) return true;
  return false;
}

// The status of a solved frame (mvrp.h): the integrity check (with exclusion under the integrity
// rule, re-solving with `solve`), then the divergence rules on the final solution.
void Finish(const Intrinsics& K, double pitch_deg, const std::vector<Eigen::Vector3d>& beacons,
            const std::vector<Eigen::Vector2d>& extracted, const Pose& initial,
            const MvrpOptions& o, int frames_since_trusted, const SubsetSolver& solve,
            const PointWhitenings* whitenings, FrameEstimate* out) {
  out->integrity = CheckIntegrity(K, pitch_deg, beacons, extracted, o.Integrity(), solve,
                                  &out->pairs, &out->pose, whitenings);
  out->pose = WrapAngles(out->pose);
  out->reproj_rms_px = ReprojectionRms(K, pitch_deg, beacons, extracted, out->pairs, out->pose);
  if (Diverged(out->pose, initial, out->reproj_rms_px, o, frames_since_trusted)) {
    out->status = FrameStatus::kDiverged;
  } else if (!o.integrity) {
    out->status = FrameStatus::kOk;
  } else {
    switch (out->integrity.verdict) {
      case IntegrityVerdict::kPassed:
        out->status = FrameStatus::kOk;
        break;
      case IntegrityVerdict::kUnchecked:
        out->status = FrameStatus::kUnchecked;
        break;
      case IntegrityVerdict::kInconsistent:
        out->status = FrameStatus::kInconsistent;
        break;
      case IntegrityVerdict::kUnavailable:
        out->status = FrameStatus::kUnavailable;
        break;
    }
  }
}

// The whitenings of the points' covariances (null without: sigma_px for every point).
const PointWhitenings* Whitenings(const PointCovariances* cov, size_t points, double sigma_px,
                                  PointWhitenings* storage) {
  if (!cov || cov->empty()) return nullptr;
  *storage = WhitenPoints(*cov, sigma_px);
  storage->resize(points, Eigen::Matrix2d::Identity() / sigma_px);
  return storage;
}

}  // namespace

template <class O, class V>
void MvrpOptions::Visit(O& o, V&& v) {
  constexpr double kNoUpper = 1e300;
  v("t1_px", o.t1_px, 0.0, true, kNoUpper, "§4.2 T1: matching radius, px");
  v("t2_percent", o.t2_percent, 0.0, true, kNoUpper, "§4.2 T2: gross-error bound, percent");
  v("max_iterations", o.max_iterations, 1.0, true, kNoUpper,
    "cap on the outer loop of §4 steps 1-5");
  v("tolerance", o.tolerance, 0.0, false, kNoUpper,
    "stop when the pose change (metres; radians) is below this");
  v("lm_max_iterations", o.lm_max_iterations, 1.0, true, kNoUpper, "Ceres LM iterations per solve");
  v("diverged_rms_px", o.diverged_rms_px, 0.0, false, kNoUpper,
    "final reprojection RMS above this: diverged");
  v("diverged_step_m", o.diverged_step_m, 0.0, false, kNoUpper,
    "position change from the initial value above this: diverged");
  v("diverged_step_deg", o.diverged_step_deg, 0.0, false, kNoUpper,
    "any angle change above this: diverged");
  v("gross_error_worst_only", o.gross_error_worst_only, 0.0, true, 1.0,
    "remove only the worst flagged pair per pass (0: every flagged pair, the paper)");
  v("min_pairs", o.min_pairs, 3.0, true, 1000.0, "fewer surviving pairs than this: lost");
  v("integrity", o.integrity, 0.0, true, 1.0,
    "the status rule: 1 the integrity rule, 0 the paper's");
  IntegrityOptions::Visit(o.monitor, v);
}

std::string MvrpOptionsMarkdown() {
  std::vector<OptionDoc> docs;
  AppendDeclaredOptionDocs<MvrpOptions>("", &docs);
  return OptionsMarkdownTable(docs);
}

std::string MvrpOptions::Check() const {
  std::string e;
  Visit(*this, FirstOptionError{&e});
  if (e.empty() && !(std::isfinite(sigma_px) && sigma_px > 0))
    e = "expected a finite number > 0 for sigma_px, got " + std::to_string(sigma_px);
  return e;
}

IntegrityOptions MvrpOptions::Integrity() const {
  IntegrityOptions o = monitor;
  o.sigma_px = sigma_px;
  o.exclusion = monitor.exclusion && integrity;
  o.fault_pl = monitor.fault_pl && integrity;
  return o;
}

std::string SetMvrpOption(MvrpOptions* o, const std::string& key, double value) {
  return SetDeclaredOption(o, key, value);
}

std::map<std::string, double> MvrpOptionValues(const MvrpOptions& o) {
  return DeclaredOptionValues(o);
}

const char* ToString(FrameStatus s) {
  switch (s) {
    case FrameStatus::kOk:
      return "ok";
    case FrameStatus::kLost:
      return "lost";
    case FrameStatus::kDiverged:
      return "diverged";
    case FrameStatus::kUnchecked:
      return "unchecked";
    case FrameStatus::kInconsistent:
      return "inconsistent";
    case FrameStatus::kUnavailable:
      return "unavailable";
    case FrameStatus::kAmbiguous:
      return "ambiguous";
  }
  return "?";
}

bool UsableAsInitialValue(FrameStatus s) {
  return s == FrameStatus::kOk || s == FrameStatus::kUnavailable || s == FrameStatus::kUnchecked;
}

MvrpEstimator::MvrpEstimator(const Intrinsics& K, double pitch_deg,
                             std::vector<Eigen::Vector3d> beacons_tanker, const MvrpOptions& o)
    : K_(K), pitch_deg_(pitch_deg), beacons_(std::move(beacons_tanker)), options_(o) {}

FrameEstimate MvrpEstimator::Estimate(const std::vector<Eigen::Vector2d>& extracted,
                                      const Pose& initial, int frames_since_trusted,
                                      const PointCovariances* cov) const {
  FrameEstimate out;
  PointWhitenings storage;
  const PointWhitenings* w = Whitenings(cov, extracted.size(), options_.sigma_px, &storage);
  out.pose = initial;
  out.status = FrameStatus::kLost;

  LmPoseOptions lm;
  lm.max_iterations = options_.lm_max_iterations;

  const size_t n = beacons_.size();
  std::vector<Eigen::Vector2d> projected(n);
  std::vector<bool> in_front(n);
  Pose current = initial;
  for (int pass = 0; pass < options_.max_iterations; ++pass) {
    out.iterations = pass + 1;
    // Steps 1-2: the imaging model at the current estimate and the beacons' images.
    const auto t_match = Clock::now();
    const Eigen::Matrix4d camera_from_tanker = CameraFromTanker(current, pitch_deg_);
    for (size_t i = 0; i < n; ++i) {
      const Projection p = Project(K_, camera_from_tanker, beacons_[i]);
      projected[i] = p.uv;
      in_front[i] = p.in_front;
    }
    // Step 4: matching and gross error elimination.
    std::vector<Match> pairs = MatchMutualNearest(projected, in_front, extracted);
    std::vector<Match> rejected;
    EliminateGrossErrors(options_.t1_px, options_.t2_percent, options_.gross_error_worst_only,
                         &pairs, &rejected);
    out.t_match_ms += MsSince(t_match);
    out.pairs = std::move(pairs);
    out.rejected = std::move(rejected);
    // LM needs N_M >= 3 (§4.3); min_pairs may ask for more: lost, initial carried forward.
    if (static_cast<int>(out.pairs.size()) < options_.min_pairs) {
      out.pose = initial;
      out.status = FrameStatus::kLost;
      out.reproj_rms_px = 0;
      return out;
    }

    // Step 5: LM from the current estimate.
    const auto t_lm = Clock::now();
    Pose next = current;
    const bool ok =
        SolveLmPose(K_, pitch_deg_, beacons_, extracted, out.pairs, current, lm, &next, nullptr, w);
    out.t_lm_ms += MsSince(t_lm);
    if (!ok) {  // the solver gave nothing usable: report where we are, diverged
      out.pose = WrapAngles(current);
      out.status = FrameStatus::kDiverged;
      out.reproj_rms_px = ReprojectionRms(K_, pitch_deg_, beacons_, extracted, out.pairs, out.pose);
      return out;
    }
    const double change = PoseChange(next, current);
    current = next;
    if (change < options_.tolerance) break;
  }

  // Here the loop ran at least once and every pass solved.
  out.pose = WrapAngles(current);
  const auto t_fde = Clock::now();
  const SubsetSolver solve = [&](const std::vector<Match>& subset, Pose* p) {
    Pose next = *p;
    if (!SolveLmPose(K_, pitch_deg_, beacons_, extracted, subset, *p, lm, &next, nullptr, w))
      return false;
    *p = next;
    return true;
  };
  Finish(K_, pitch_deg_, beacons_, extracted, initial, options_, frames_since_trusted, solve, w,
         &out);
  out.t_lm_ms += MsSince(t_fde);
  return out;
}

FrameEstimate SolvePnpEstimate(const Intrinsics& K, double pitch_deg,
                               const std::vector<Eigen::Vector3d>& beacons,
                               const std::vector<Eigen::Vector2d>& extracted,
                               const std::vector<Match>& pairs, const Pose& initial,
                               const MvrpOptions& o, int frames_since_trusted,
                               const PointCovariances* cov) {
  FrameEstimate out;
  PointWhitenings storage;
  const PointWhitenings* w = Whitenings(cov, extracted.size(), o.sigma_px, &storage);
  out.pose = initial;
  out.pairs = pairs;
  out.iterations = 1;
  if (static_cast<int>(pairs.size()) < o.min_pairs) {
    out.status = FrameStatus::kLost;
    return out;
  }
  const auto t0 = Clock::now();
  Pose solved = initial;
  const bool ok = SolvePnpPose(K, pitch_deg, beacons, extracted, pairs, initial, &solved);
  out.pose = WrapAngles(solved);
  if (!ok) {
    out.reproj_rms_px = ReprojectionRms(K, pitch_deg, beacons, extracted, pairs, out.pose);
    out.status = FrameStatus::kDiverged;
    out.t_lm_ms = MsSince(t0);
    return out;
  }
  const SubsetSolver solve = [&](const std::vector<Match>& subset, Pose* p) {
    return SolvePnpPose(K, pitch_deg, beacons, extracted, subset, *p, p);
  };
  // solvePnP's solve is unweighted: its subsets' solutions are solvePnP's, not the weighted least
  // squares the linearised single-fault levels compute, so they are re-solved (estimator/
  // integrity.h fault_pl_resolve).
  MvrpOptions resolved = o;
  resolved.monitor.fault_pl_resolve = true;
  Finish(K, pitch_deg, beacons, extracted, initial, resolved, frames_since_trusted, solve, w, &out);
  out.t_lm_ms = MsSince(t0);
  return out;
}

}  // namespace mvrp
