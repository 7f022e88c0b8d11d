#include "estimator/integrity.h"
#include "estimator/lm_pose.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "estimator/covariance.h"

namespace mvrp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// log Gamma(a) for a > 0 (Lanczos, g = 7, 9 terms; ~1e-15 relative), thread-safe unlike lgamma.
double LogGamma(double a) {
  static const double c[9] = {0.99999999999980993,  676.5203681218851,     -1259.1392167224028,
                              771.32342877765313,   -176.61502916214059,   12.507343278686905,
                              -0.13857109526572012, 9.9843695780195716e-6, 1.5056327351493116e-7};
  if (a < 0.5) return std::log(M_PI / std::abs(std::sin(M_PI * a))) - LogGamma(1.0 - a);
  a -= 1.0;
  double s = c[0];
  const double t = a + 7.5;
  for (int i = 1; i < 9; ++i) s += c[i] / (a + i);
  return 0.5 * std::log(2 * M_PI) + (a + 0.5) * std::log(t) - t + std::log(s);
}

// P(a, x) by its series (x < a + 1).
double GammaPSeries(double a, double x) {
  double ap = a, del = 1.0 / a, sum = del;
  for (int n = 0; n < 10000; ++n) {
    ap += 1.0;
    del *= x / ap;
    sum += del;
    if (std::abs(del) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - LogGamma(a));
}

// Q(a, x) = 1 - P(a, x) by its continued fraction (x >= a + 1), modified Lentz.
double GammaQFraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - LogGamma(a)) * h;
}

double GammaQ(double a, double x) {
  if (x <= 0) return 1.0;
  return x < a + 1.0 ? 1.0 - GammaPSeries(a, x) : GammaQFraction(a, x);
}

double ChiSquarePdf(double x, int dof) {
  if (x <= 0) return 0;
  const double k = 0.5 * dof;
  return std::exp((k - 1.0) * std::log(x) - 0.5 * x - k * std::log(2.0) - LogGamma(k));
}

// Rough standard normal quantile (Abramowitz & Stegun 26.2.23, |error| < 4.5e-4): a start only.
double RoughNormalQuantile(double p) {
  const double q = p < 0.5 ? p : 1.0 - p;
  const double t = std::sqrt(-2.0 * std::log(q));
  const double z = t - (2.515517 + 0.802853 * t + 0.010328 * t * t) /
                           (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
  return p < 0.5 ? -z : z;
}

double LargestEigenvalue(const Eigen::Matrix3d& m) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m, Eigen::EigenvaluesOnly);
  return eig.eigenvalues()[2];
}

}  // namespace

double RegularizedGammaP(double a, double x) {
  if (!(a > 0) || std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
  if (x <= 0) return 0.0;
  if (x == kInf) return 1.0;
  return x < a + 1.0 ? GammaPSeries(a, x) : 1.0 - GammaQFraction(a, x);
}

double ChiSquareCdf(double x, int dof) { return RegularizedGammaP(0.5 * dof, 0.5 * x); }

double ChiSquareQuantile(double p, int dof) {
  if (dof < 1 || !(p > 0) || !(p < 1)) return std::numeric_limits<double>::quiet_NaN();
  const double a = 0.5 * dof;
  // g(x) increases with x and is zero at the quantile; the upper tail is used above the median
  // so that 1 - p keeps its digits.
  const bool upper = p > 0.5;
  const double q = 1.0 - p;
  auto g = [&](double x) {
    return upper ? q - GammaQ(a, 0.5 * x) : RegularizedGammaP(a, 0.5 * x) - p;
  };
  // Wilson–Hilferty start.
  const double h = 2.0 / (9.0 * dof);
  double x = dof * std::pow(std::max(1e-3, 1.0 - h + RoughNormalQuantile(p) * std::sqrt(h)), 3);
  double lo = 0, hi = std::max(2 * x, 1.0);
  while (g(hi) < 0) hi *= 2;
  x = std::clamp(x, lo, hi);
  for (int i = 0; i < 200; ++i) {
    const double gx = g(x);
    if (gx == 0) return x;
    (gx < 0 ? lo : hi) = x;
    const double pdf = ChiSquarePdf(x, dof);
    double next = pdf > 0 ? x - gx / pdf : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-13 * std::max(1.0, x)) return next;
    x = next;
  }
  return x;
}

std::string CheckOptionValue(const char* key, double value, double lower, bool lower_inclusive,
                             double upper, bool integral) {
  std::ostringstream e;
  e.precision(15);  // integers print whole (3000000000, not 3e+09)
  const bool finite = std::isfinite(value);
  const bool integral_ok = !integral || (finite && value == std::floor(value) && value <= 1e9);
  const bool range_ok =
      finite && (lower_inclusive ? value >= lower : value > lower) && value <= upper;
  if (integral_ok && range_ok) return "";
  e << "expected " << (integral ? "an integer " : "a finite number ")
    << (lower_inclusive ? ">= " : "> ") << lower;
  if (upper < 1e300) e << " and <= " << upper;
  e << " for " << key << ", got " << value;
  return e.str();
}

std::string IntegrityOptions::Check() const {
  std::string e = CheckOptionValue("sigma_px", sigma_px, 0.0, false, 1e300, false);
  Visit(*this, FirstOptionError{&e});
  return e;
}

const char* ToString(IntegrityVerdict v) {
  switch (v) {
    case IntegrityVerdict::kPassed:
      return "passed";
    case IntegrityVerdict::kUnchecked:
      return "unchecked";
    case IntegrityVerdict::kInconsistent:
      return "inconsistent";
    case IntegrityVerdict::kUnavailable:
      return "unavailable";
  }
  return "?";
}

namespace {

void SetVerdict(const IntegrityOptions& options, IntegrityResult* r) {
  if (!r->has_covariance || r->dof == 0)
    r->verdict = IntegrityVerdict::kUnchecked;
  else if (!r->passed)
    r->verdict = IntegrityVerdict::kInconsistent;
  else if (r->pl_pos_m > options.alert_limit_m || r->pl_att_deg > options.alert_limit_deg)
    r->verdict = IntegrityVerdict::kUnavailable;
  else
    r->verdict = IntegrityVerdict::kPassed;
}

}  // namespace

IntegrityResult EvaluateIntegrity(const Intrinsics& K, double pitch_deg,
                                  const std::vector<Eigen::Vector3d>& beacons_tanker,
                                  const std::vector<Eigen::Vector2d>& extracted,
                                  const std::vector<Match>& pairs, const Pose& pose,
                                  const IntegrityOptions& options,
                                  const PointWhitenings* whitenings) {
  IntegrityResult r;
  const int n = static_cast<int>(pairs.size());
  if (n < 3) return r;  // unchecked, no covariance
  r.dof = 2 * n - 6;
  // The statistic: squared reprojection residuals in units of sigma_px, or whitened.
  const Eigen::Matrix4d camera_from_tanker = CameraFromTanker(pose, pitch_deg);
  std::vector<Eigen::Vector3d> used;
  PointWhitenings used_w;
  double sum = 0;
  for (const Match& m : pairs) {
    const Projection p = Project(K, camera_from_tanker, beacons_tanker.at(m.beacon));
    const Eigen::Vector2d res = p.uv - extracted.at(m.point);
    if (!p.in_front)
      sum += kInf;
    else
      sum += whitenings ? (whitenings->at(m.point) * res).squaredNorm() : res.squaredNorm();
    used.push_back(beacons_tanker.at(m.beacon));
    if (whitenings) used_w.push_back(whitenings->at(m.point));
  }
  r.chi2 = whitenings ? sum : sum / (options.sigma_px * options.sigma_px);
  if (r.dof > 0) {
    r.chi2_threshold = ChiSquareQuantile(1.0 - options.false_alarm, r.dof);
    r.passed = r.chi2 <= r.chi2_threshold;
  }
  r.has_covariance = whitenings
                         ? PoseCovariance(K, pitch_deg, used, pose, used_w, &r.cov)
                         : PoseCovariance(K, pitch_deg, used, pose, options.sigma_px, &r.cov);
  if (r.has_covariance) {
    r.sigma = r.cov.diagonal().cwiseMax(0.0).cwiseSqrt();
    // Half the risk each to position and attitude (see the header).
    const double k2 = ChiSquareQuantile(1.0 - 0.5 * options.integrity_risk, 3);
    r.pl_pos_m = std::sqrt(k2 * std::max(0.0, LargestEigenvalue(r.cov.block<3, 3>(0, 0))));
    r.pl_att_deg = std::sqrt(k2 * std::max(0.0, LargestEigenvalue(r.cov.block<3, 3>(3, 3))));
    r.pl_pos_fault_free_m = r.pl_pos_m;
    r.pl_att_fault_free_deg = r.pl_att_deg;
  } else {
    r.cov.setZero();
  }
  SetVerdict(options, &r);
  return r;
}

std::vector<std::pair<int, int>> MirrorPairs(const std::vector<Eigen::Vector3d>& beacons_tanker) {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(beacons_tanker.size());
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& b = beacons_tanker[i];
    if (std::abs(b.x()) < 0.01) continue;
    const Eigen::Vector3d mirrored(-b.x(), b.y(), b.z());
    for (int j = i + 1; j < n; ++j)
      if ((beacons_tanker[j] - mirrored).norm() < 0.01) out.emplace_back(i, j);
  }
  return out;
}

namespace {

// Raises r's protection levels to the separation of `other` from `pose` plus the given levels.
void RaiseBySeparation(const Pose& other, const Pose& pose, double pl_pos_m, double pl_att_deg,
                       IntegrityResult* r) {
  const Eigen::Matrix<double, 6, 1> d = PoseDifference(other, pose);
  r->pl_pos_m = std::max(r->pl_pos_m, d.head<3>().norm() + pl_pos_m);
  r->pl_att_deg = std::max(r->pl_att_deg, d.tail<3>().norm() + pl_att_deg);
}

// The whitened normal equations of the pairs but `skip` at `pose`: N = J^T J and g = J^T r, with J
// in (m, deg) columns (as PoseCovariance and PoseDifference) and the rows whitened (or / sigma_px).
// false when a beacon is behind the camera.
bool WhitenedNormalEquations(const Intrinsics& K, double pitch_deg,
                             const std::vector<Eigen::Vector3d>& used,
                             const std::vector<Eigen::Vector2d>& extracted,
                             const std::vector<Match>& pairs, int skip, const Pose& pose,
                             const IntegrityOptions& options, const PointWhitenings* whitenings,
                             Eigen::Matrix<double, 6, 6>* N, Eigen::Matrix<double, 6, 1>* g) {
  Eigen::Matrix<double, Eigen::Dynamic, 6> J;
  if (!ProjectionJacobian(K, pitch_deg, used, pose, &J)) return false;
  Eigen::Matrix<double, 6, 1> scale;
  scale << 1, 1, 1, DegToRad(1), DegToRad(1), DegToRad(1);
  const Eigen::Matrix4d camera_from_tanker = CameraFromTanker(pose, pitch_deg);
  N->setZero();
  g->setZero();
  for (int i = 0; i < static_cast<int>(pairs.size()); ++i) {
    if (i == skip) continue;
    const Projection p = Project(K, camera_from_tanker, used[i]);
    if (!p.in_front) return false;
    const Eigen::Matrix2d W = whitenings ? whitenings->at(pairs[i].point)
                                         : Eigen::Matrix2d::Identity() / options.sigma_px;
    const Eigen::Matrix<double, 2, 6> Ji = W * J.block<2, 6>(2 * i, 0) * scale.asDiagonal();
    const Eigen::Vector2d ri = W * (p.uv - extracted.at(pairs[i].point));
    *N += Ji.transpose() * Ji;
    *g += Ji.transpose() * ri;
  }
  return true;
}

// The single-fault protection levels without the full solver (see the header): each subset's
// solution by Gauss-Newton on the whitened normal equations, starting at the full solution. Its
// first step is the linearised rank-two downdate, X(k) - X = -(N - J_k^T J_k)^-1 (J^T r - J_k^T
// r_k); up to four more relinearised steps follow it where the pair pulled the solution far enough
// for the model to bend. P(k) is the inverse of the subset's N at its solution. Raises r's
// protection levels as the re-solved ones do.
void LinearisedFaultProtectionLevels(const Intrinsics& K, double pitch_deg,
                                     const std::vector<Eigen::Vector3d>& beacons_tanker,
                                     const std::vector<Eigen::Vector2d>& extracted,
                                     const IntegrityOptions& options,
                                     const std::vector<Match>& pairs, const Pose& pose,
                                     const PointWhitenings* whitenings, IntegrityResult* r) {
  const int n = static_cast<int>(pairs.size());
  std::vector<Eigen::Vector3d> used;
  for (const Match& m : pairs) used.push_back(beacons_tanker.at(m.beacon));
  const double k2 = ChiSquareQuantile(1.0 - 0.5 * options.integrity_risk, 3);
  for (int k = 0; k < n; ++k) {
    ++r->fault_subsets;
    Pose p = pose;
    Eigen::Matrix<double, 6, 6> Pk;
    bool solved = false;
    for (int it = 0; it < 5; ++it) {
      Eigen::Matrix<double, 6, 6> N;
      Eigen::Matrix<double, 6, 1> g;
      if (!WhitenedNormalEquations(K, pitch_deg, used, extracted, pairs, k, p, options, whitenings,
                                   &N, &g))
        break;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(N);
      const Eigen::Matrix<double, 6, 1> lambda = eig.eigenvalues();  // ascending
      if (eig.info() != Eigen::Success || !(lambda[5] > 0) || !(lambda[0] > 1e-12 * lambda[5]))
        break;
      const Eigen::Matrix<double, 6, 6> V = eig.eigenvectors();
      Pk = V * lambda.cwiseInverse().asDiagonal() * V.transpose();
      const Eigen::Matrix<double, 6, 1> step = -Pk * g;
      if (!step.allFinite()) break;
      p = Pose::FromVector(p.Vector() + step);
      solved = true;
      if (step.head<3>().norm() < 1e-7 && step.tail<3>().norm() < 1e-7) break;
    }
    if (!solved) {  // a subset that cannot be solved bounds nothing: no protection
      r->pl_pos_m = r->pl_att_deg = kInf;
      return;
    }
    const double pl_pos = std::sqrt(k2 * std::max(0.0, LargestEigenvalue(Pk.block<3, 3>(0, 0))));
    const double pl_att = std::sqrt(k2 * std::max(0.0, LargestEigenvalue(Pk.block<3, 3>(3, 3))));
    RaiseBySeparation(p, pose, pl_pos, pl_att, r);
  }
}

// The single-fault protection levels (solution separation, see the header) of a solution whose
// test passed; they only raise r's protection levels, and with them possibly its verdict.
void FaultProtectionLevels(const Intrinsics& K, double pitch_deg,
                           const std::vector<Eigen::Vector3d>& beacons_tanker,
                           const std::vector<Eigen::Vector2d>& extracted,
                           const IntegrityOptions& options, const SubsetSolver& solve,
                           const std::vector<Match>& pairs, const Pose& pose,
                           const PointWhitenings* whitenings, IntegrityResult* r) {
  const int n = static_cast<int>(pairs.size());
  if (!options.fault_pl || r->verdict != IntegrityVerdict::kPassed || n < 4) return;
  if (!options.fault_pl_resolve) {
    LinearisedFaultProtectionLevels(K, pitch_deg, beacons_tanker, extracted, options, pairs, pose,
                                    whitenings, r);
    SetVerdict(options, r);
    return;
  }
  for (int k = 0; k < n; ++k) {
    std::vector<Match> subset;
    for (int i = 0; i < n; ++i)
      if (i != k) subset.push_back(pairs[i]);
    Pose p = pose;
    ++r->fault_subsets;
    IntegrityResult s;
    if (solve(subset, &p))
      s = EvaluateIntegrity(K, pitch_deg, beacons_tanker, extracted, subset, p, options,
                            whitenings);
    if (!s.has_covariance) {  // a subset that cannot be solved bounds nothing: no protection
      r->pl_pos_m = r->pl_att_deg = kInf;
      break;
    }
    RaiseBySeparation(p, pose, s.pl_pos_fault_free_m, s.pl_att_fault_free_deg, r);
  }
  SetVerdict(options, r);
}

// A subset that passed the test during exclusion: its solution and fault-free protection levels.
struct Candidate {
  Pose pose;
  double pl_pos_m, pl_att_deg;
};

// The bound after exclusion (see the header): the fault-free subset is among those that passed
// (with probability 1 - false_alarm), not necessarily the one chosen, so the output's error is
// bounded by its separation from each passing subset's solution plus that subset's fault-free
// protection level.
void BoundAfterExclusion(const std::vector<Candidate>& passing, const Pose& chosen,
                         const IntegrityOptions& options, IntegrityResult* r) {
  r->exclusion_candidates = static_cast<int>(passing.size());
  for (const Candidate& c : passing) RaiseBySeparation(c.pose, chosen, c.pl_pos_m, c.pl_att_deg, r);
  SetVerdict(options, r);
}

// The indices into pairs of each mirror pair of beacons (MirrorPairs) that both have a pair.
std::vector<std::pair<int, int>> PairedMirrors(const std::vector<Eigen::Vector3d>& beacons_tanker,
                                               const std::vector<Match>& pairs) {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(pairs.size());
  for (const auto& [bi, bj] : MirrorPairs(beacons_tanker)) {
    int ii = -1, jj = -1;
    for (int k = 0; k < n; ++k) {
      if (pairs[k].beacon == bi) ii = k;
      if (pairs[k].beacon == bj) jj = k;
    }
    if (ii >= 0 && jj >= 0) out.emplace_back(ii, jj);
  }
  return out;
}

}  // namespace

IntegrityResult CheckIntegrity(const Intrinsics& K, double pitch_deg,
                               const std::vector<Eigen::Vector3d>& beacons_tanker,
                               const std::vector<Eigen::Vector2d>& extracted,
                               const IntegrityOptions& options, const SubsetSolver& solve,
                               std::vector<Match>* pairs, Pose* pose,
                               const PointWhitenings* whitenings) {
  IntegrityResult first = EvaluateIntegrity(K, pitch_deg, beacons_tanker, extracted, *pairs, *pose,
                                            options, whitenings);
  first.alarm = first.dof > 0 && !first.passed;
  const int n = static_cast<int>(pairs->size());
  if (first.verdict != IntegrityVerdict::kInconsistent || !options.exclusion || n < 5) {
    FaultProtectionLevels(K, pitch_deg, beacons_tanker, extracted, options, solve, *pairs, *pose,
                          whitenings, &first);
    return first;
  }

  int tried = 0;
  bool found = false;
  IntegrityResult best;
  std::vector<Match> best_pairs;
  Pose best_pose;
  std::vector<Candidate> passing;  // every subset that passed, for the bound after exclusion
  // Re-solves without the pairs at the given indices; keeps the passing subset with the lowest T.
  bool bound_only = false;  // a subset evaluated only for the bound, never chosen
  auto try_without = [&](std::initializer_list<int> drop) {
    std::vector<Match> subset, removed;
    for (int i = 0; i < n; ++i)
      (std::find(drop.begin(), drop.end(), i) != drop.end() ? removed : subset)
          .push_back((*pairs)[i]);
    Pose p = *pose;
    ++tried;
    if (!solve(subset, &p)) return;
    IntegrityResult r =
        EvaluateIntegrity(K, pitch_deg, beacons_tanker, extracted, subset, p, options, whitenings);
    if (r.passed && r.has_covariance)
      passing.push_back({p, r.pl_pos_fault_free_m, r.pl_att_fault_free_deg});
    if (bound_only || !r.passed || (found && r.chi2 >= best.chi2)) return;
    found = true;
    best = std::move(r);
    best.excluded = std::move(removed);
    best_pairs = std::move(subset);
    best_pose = p;
  };
  for (int i = 0; i < n; ++i) try_without({i});
  // The mirror pairs: to exclude when no single pair does, and (when one did) so that the bound
  // after exclusion also counts a mirror-pair fault whose subset passes.
  bound_only = found;
  if (n >= 6)
    for (const auto& [ii, jj] : PairedMirrors(beacons_tanker, *pairs)) try_without({ii, jj});
  if (!found) {
    first.subsets_tried = tried;
    return first;
  }
  best.subsets_tried = tried;
  best.alarm = true;
  *pairs = std::move(best_pairs);
  *pose = best_pose;
  FaultProtectionLevels(K, pitch_deg, beacons_tanker, extracted, options, solve, *pairs, *pose,
                        whitenings, &best);
  BoundAfterExclusion(passing, best_pose, options, &best);
  return best;
}

}  // namespace mvrp
