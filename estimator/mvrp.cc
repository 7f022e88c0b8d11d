#include "estimator/mvrp.h"

#include <algorithm>

#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

#include "estimator/lm_pose.h"
#include "estimator/pnp.h"

namespace mvrp {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Option keys, one table: name, whether integral, and the valid range (inclusive lower bound when
// lower_inclusive, else strict).
struct OptionSpec {
  const char* key;
  bool integral;
  double lower;
  bool lower_inclusive;
  double upper = 1e300;  // inclusive
};
constexpr OptionSpec kOptionSpecs[] = {
    {"t1_px", false, 0.0, true},
    {"t2_percent", false, 0.0, true},
    {"max_iterations", true, 1.0, true},
    {"tolerance", false, 0.0, false},
    {"lm_max_iterations", true, 1.0, true},
    {"diverged_rms_px", false, 0.0, false},
    {"diverged_step_m", false, 0.0, false},
    {"diverged_step_deg", false, 0.0, false},
    {"gross_error_worst_only", true, 0.0, true, 1.0},
    {"min_pairs", true, 3.0, true, 1000.0},
};

const OptionSpec* FindSpec(const std::string& key) {
  for (const OptionSpec& s : kOptionSpecs) {
    if (key == s.key) return &s;
  }
  return nullptr;
}

// "" or "expected ..., got ..." for a value of the given key.
std::string CheckValue(const OptionSpec& s, double value) {
  std::ostringstream e;
  e.precision(15);  // integers print whole (3000000000, not 3e+09)
  const bool finite = std::isfinite(value);
  const bool integral_ok = !s.integral || (finite && value == std::floor(value) && value <= 1e9);
  const bool range_ok =
      finite && (s.lower_inclusive ? value >= s.lower : value > s.lower) && value <= s.upper;
  if (integral_ok && range_ok) return "";
  e << "expected " << (s.integral ? "an integer " : "a finite number ")
    << (s.lower_inclusive ? ">= " : "> ") << s.lower;
  if (s.upper < 1e300) e << " and <= " << s.upper;
  e << " for " << s.key << ", got " << value;
  return e.str();
}

double* Field(MvrpOptions* o, const std::string& key, int** int_field) {
  *int_field = nullptr;
  if (key == "t1_px") return &o->t1_px;
  if (key == "t2_percent") return &o->t2_percent;
  if (key == "tolerance") return &o->tolerance;
  if (key == "diverged_rms_px") return &o->diverged_rms_px;
  if (key == "diverged_step_m") return &o->diverged_step_m;
  if (key == "diverged_step_deg") return &o->diverged_step_deg;
  if (key == "max_iterations") *int_field = &o->max_iterations;
  if (key == "lm_max_iterations") *int_field = &o->lm_max_iterations;
  if (key == "gross_error_worst_only") *int_field = &o->gross_error_worst_only;
  if (key == "min_pairs") *int_field = &o->min_pairs;
  return nullptr;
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
  const Eigen::Vector3d dp(result.x - initial.x, result.y - initial.y, result.z - initial.z);
  if (!(dp.norm() <= o.diverged_step_m * scale)) return true;
  const double dangles[3] = {result.psi - initial.psi, result.theta - initial.theta,
                             result.phi - initial.phi};
  for (double d : dangles) {
    if (!(std::abs(WrapDegrees(d)) <= o.diverged_step_deg)) return true;
  }
  return false;
}

}  // namespace

std::string MvrpOptions::Check() const {
  const std::map<std::string, double> values = MvrpOptionValues(*this);
  for (const OptionSpec& s : kOptionSpecs) {
    const std::string e = CheckValue(s, values.at(s.key));
    if (!e.empty()) return e;
  }
  return "";
}

std::string SetMvrpOption(MvrpOptions* o, const std::string& key, double value) {
  const OptionSpec* spec = FindSpec(key);
  if (!spec) {
    std::ostringstream e;
    e << "expected one of";
    for (const OptionSpec& s : kOptionSpecs) e << " " << s.key;
    e << ", got '" << key << "'";
    return e.str();
  }
  const std::string e = CheckValue(*spec, value);
  if (!e.empty()) return e;
  int* int_field = nullptr;
  double* field = Field(o, key, &int_field);
  if (field) *field = value;
  if (int_field) *int_field = static_cast<int>(value);
  return "";
}

std::map<std::string, double> MvrpOptionValues(const MvrpOptions& o) {
  return {{"t1_px", o.t1_px},
          {"t2_percent", o.t2_percent},
          {"max_iterations", o.max_iterations},
          {"tolerance", o.tolerance},
          {"lm_max_iterations", o.lm_max_iterations},
          {"diverged_rms_px", o.diverged_rms_px},
          {"diverged_step_m", o.diverged_step_m},
          {"diverged_step_deg", o.diverged_step_deg},
          {"gross_error_worst_only", o.gross_error_worst_only},
          {"min_pairs", o.min_pairs}};
}

const char* ToString(FrameStatus s) {
  switch (s) {
    case FrameStatus::kOk:
      return "ok";
    case FrameStatus::kLost:
      return "lost";
    case FrameStatus::kDiverged:
      return "diverged";
  }
  return "?";
}

MvrpEstimator::MvrpEstimator(const Intrinsics& K, double pitch_deg,
                             std::vector<Eigen::Vector3d> beacons_tanker, const MvrpOptions& o)
    : K_(K), pitch_deg_(pitch_deg), beacons_(std::move(beacons_tanker)), options_(o) {}

FrameEstimate MvrpEstimator::Estimate(const std::vector<Eigen::Vector2d>& extracted,
                                      const Pose& initial, int frames_since_trusted) const {
  FrameEstimate out;
  out.pose = initial;
  out.status = FrameStatus::kLost;

  LmPoseOptions lm;
  lm.max_iterations = options_.lm_max_iterations;

  const size_t n = beacons_.size();
  std::vector<Eigen::Vector2d> projected(n);
  std::vector<bool> in_front(n);
  Pose current = initial;
  bool solved = false;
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
    EliminateGrossErrors(options_.t1_px, options_.t2_percent, options_.gross_error_worst_only != 0,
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
    const bool ok = SolveLmPose(K_, pitch_deg_, beacons_, extracted, out.pairs, current, lm, &next);
    out.t_lm_ms += MsSince(t_lm);
    if (!ok) {  // the solver gave nothing usable: report where we are, diverged
      out.pose = WrapAngles(current);
      out.status = FrameStatus::kDiverged;
      out.reproj_rms_px = ReprojectionRms(K_, pitch_deg_, beacons_, extracted, out.pairs, out.pose);
      return out;
    }
    solved = true;
    const double change = PoseChange(next, current);
    current = next;
    if (change < options_.tolerance) break;
  }

  out.pose = WrapAngles(current);
  out.reproj_rms_px = ReprojectionRms(K_, pitch_deg_, beacons_, extracted, out.pairs, out.pose);
  out.status =
      solved && !Diverged(out.pose, initial, out.reproj_rms_px, options_, frames_since_trusted)
          ? FrameStatus::kOk
          : FrameStatus::kDiverged;
  return out;
}

FrameEstimate SolvePnpEstimate(const Intrinsics& K, double pitch_deg,
                               const std::vector<Eigen::Vector3d>& beacons,
                               const std::vector<Eigen::Vector2d>& extracted,
                               const std::vector<Match>& pairs, const Pose& initial,
                               const MvrpOptions& o, int frames_since_trusted) {
  FrameEstimate out;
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
  out.t_lm_ms = MsSince(t0);
  out.pose = WrapAngles(solved);
  out.reproj_rms_px = ReprojectionRms(K, pitch_deg, beacons, extracted, pairs, out.pose);
  out.status = ok && !Diverged(out.pose, initial, out.reproj_rms_px, o, frames_since_trusted)
                   ? FrameStatus::kOk
                   : FrameStatus::kDiverged;
  return out;
}

}  // namespace mvrp
