// Integrity of one pose estimate (after GNSS RAIM): how far off the estimate may be, from the
// estimate itself, with no truth to compare with.
//
// At the least-squares solution X with N pairs and the detector's nominal per-axis pixel noise
// sigma_px (i.i.d. Gaussian on u and v):
//   covariance   P = sigma_px^2 (J^T J)^-1   (estimator/covariance.h; metres and degrees)
//   residual test  T = sum_i ||e_i - pi(X, FP_i)||^2 / sigma_px^2 ~ chi2(2N - 6) without a fault;
//                the test passes when T <= chi2inv_{2N-6}(1 - false_alarm). With 2N - 6 = 0
//                (three pairs) the fit is exactly determined and nothing can be checked.
//   protection levels  the risk is split equally between position and attitude; for a Gaussian
//                error e ~ N(0, P_b) of a 3x3 block b, ||e||^2 <= lambda_max(P_b) e^T P_b^-1 e and
//                e^T P_b^-1 e ~ chi2(3), so
//                    PL_b = sqrt(chi2inv_3(1 - risk/2) lambda_max(P_b))
//                bounds the Euclidean error of the block (position in metres; the three angle
//                errors, wrapped, in degrees) with probability at least 1 - risk/2.
//   exclusion    (fault detection and exclusion) when the test fails and N >= 5: every subset
//                without one pair is re-solved and tested; when none passes and N >= 6, every
//                subset without a mirror pair of beacons (x -> -x, the symmetric layout's faults
//                come in pairs) is. The passing subset with the lowest T wins; the remaining
//                subset keeps at least 4 pairs (2 degrees of freedom).
//   single-fault protection levels (solution separation, as ARAIM's; `fault_pl`) when the test
//                passed with N >= 4 pairs: each subset without one pair k is re-solved, and
//                    PL_b = max(PL_b(all pairs), max_k ||X_b(all) - X_b(k)|| + PL_b(subset k))
//                bounds the error also when pair k is wrong (a wrong pair the test cannot see,
//                e.g. a corner of the hull's texture a few pixels from a beacon, pulls the full
//                solution away from the subset that lacks it). Each hypothesis gets the whole
//                risk: no prior probability of a fault is assumed. By default (`fault_pl_resolve`
//                0) X(k) and P(k) come from Gauss-Newton on the whitened normal equations started
//                at the full solution, without the full solver: the first step is the linearised
//                rank-two downdate ARAIM uses (J the whitened Jacobian, r the residual, N = J^T J,
//                pair k's rows J_k, r_k),
//                    X(k) - X = -(N - J_k^T J_k)^-1 (J^T r - J_k^T r_k),
//                and up to four relinearised steps follow it where the model bends; P(k) is the
//                inverse of the subset's N at X(k). `fault_pl_resolve: 1` re-solves each subset
//                with the estimator's Levenberg-Marquardt instead, for checking
//                (tests/sim/pipeline/fault_pl_test.cc compares the two on every shipped scene).
//   after exclusion (the subset chosen, X_c): the fault-free subset passes the test with
//                probability 1 - false_alarm, but it need not be the one chosen (the lowest T), so
//                    PL_b = max(PL_b(c, single-fault), max_{k passing} ||X_b(c) - X_b(k)|| +
//                    PL_b(k))
//                over every subset k that passed (with N >= 6 the mirror-pair subsets are
//                evaluated for this even when a single exclusion passed): two subsets that both
//                explain the data but disagree give a large PL (unavailable), not an ok on the
//                wrong one. The risk is integrity_risk + false_alarm.
//   per-point covariances (whitenings, imaging_model.h; vision/point_uncertainty.h): with them,
//                every sum of squares above is of whitened residuals W_i r_i (T ~ chi2(2N - 6) as
//                before), and P = (sum J_i^T W_i^T W_i J_i)^-1; sigma_px is not used.
// Assumptions: the pixel errors are zero-mean Gaussian with sigma_px (a biased detector needs a
// sigma_px that covers its bias), and a fault is a wrong pair (or a mirror pair of them) large
// enough for the test to see, or a single wrong pair the single-fault protection levels cover;
// two or more wrong pairs that fit together are covered by neither.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "estimator/imaging_model.h"
#include "estimator/matching.h"

namespace mvrp {

// Regularized lower incomplete gamma function P(a, x) = gamma(a, x) / Gamma(a), a > 0, x >= 0
// (series below a + 1, Lentz continued fraction above).
double RegularizedGammaP(double a, double x);
// Chi-square distribution with dof >= 1 degrees of freedom: P(X <= x).
double ChiSquareCdf(double x, int dof);
// Its quantile: x with P(X <= x) = p, 0 < p < 1 (Wilson–Hilferty start, then Newton and
// bisection on the CDF to 1e-12 relative).
double ChiSquareQuantile(double p, int dof);

struct IntegrityOptions {
  double sigma_px = 1.0;  // nominal per-axis pixel noise (the detector's; > 0; not a scene key)
  double integrity_risk = 1e-3;
  double false_alarm = 1e-3;
  double alert_limit_m = 2.0;
  double alert_limit_deg = 3.0;
  bool exclusion = true;
  bool fault_pl = true;
  bool fault_pl_resolve = false;  // re-solve each subset (LM) instead of the linearised downdate

  // The scene keys (the estimator's section), each declared once: key, field, range (lower
  // bound, whether it is included, upper bound), meaning. The estimator's own table
  // (estimator/mvrp.cc) visits these too, nested, as PoseLib nests RansacOptions.
  template <class O, class V>
  static void Visit(O& o, V&& v) {
    constexpr double kNoUpper = 1e300;
    v("integrity_risk", o.integrity_risk, 0.0, false, 0.5,
      "P(error beyond the protection level), position + attitude");
    v("false_alarm", o.false_alarm, 0.0, false, 0.5, "P(the residual test fails given no fault)");
    v("alert_limit_m", o.alert_limit_m, 0.0, false, kNoUpper,
      "position protection level above this: unavailable");
    v("alert_limit_deg", o.alert_limit_deg, 0.0, false, kNoUpper,
      "attitude protection level above this: unavailable");
    v("exclusion", o.exclusion, 0.0, true, 1.0, "fault detection and exclusion of one pair");
    v("fault_pl", o.fault_pl, 0.0, true, 1.0,
      "protection levels that also bound a single wrong pair (solution separation)");
    v("fault_pl_resolve", o.fault_pl_resolve, 0.0, true, 1.0,
      "solution separation by re-solving each subset (LM), not the linearised downdate");
  }
  // "" when valid, else the first problem ("expected ... for <key>, got ...").
  std::string Check() const;
};

// "" or "expected an integer >= 3 and <= 1000 for KEY, got V" (integral: whole numbers only;
// the lower bound included or not), the one check of the estimator's declared options.
std::string CheckOptionValue(const char* key, double value, double lower, bool lower_inclusive,
                             double upper, bool integral);
// A visitor for the estimator's declarations (IntegrityOptions::Visit, MvrpOptions::Visit) that
// keeps the first field outside its range in *error.
struct FirstOptionError {
  std::string* error;
  template <class T>
  void operator()(const char* key, const T& field, double lo, bool lo_in, double hi,
                  const char*) const {
    if (error->empty())
      *error = CheckOptionValue(key, static_cast<double>(field), lo, lo_in, hi,
                                !std::is_floating_point_v<T>);
  }
};

// Why a solution is or is not usable (the estimator maps it to its frame status).
enum class IntegrityVerdict {
  kPassed,        // test passed, both protection levels within the alert limits
  kUnchecked,     // 2N - 6 = 0 or J^T J singular: no test possible
  kInconsistent,  // test failed and exclusion did not recover a passing subset
  kUnavailable,   // test passed, a protection level beyond its alert limit
};
const char* ToString(IntegrityVerdict v);  // "passed", "unchecked", "inconsistent", "unavailable"

struct IntegrityResult {
  IntegrityVerdict verdict = IntegrityVerdict::kUnchecked;
  bool has_covariance = false;  // J^T J regular at the estimate (cov, sigma, PLs are set)
  int dof = 0;                  // 2N - 6 of the final pairs
  double chi2 = 0;              // T of the final pairs (px^2 / sigma_px^2)
  double chi2_threshold = 0;    // chi2inv_dof(1 - false_alarm); 0 when dof = 0
  bool passed = false;          // dof > 0 and chi2 <= chi2_threshold
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();  // m, deg
  Eigen::Matrix<double, 6, 1> sigma = Eigen::Matrix<double, 6, 1>::Zero();
  double pl_pos_m = 0, pl_att_deg = 0;  // 0 without a covariance
  // The fault-free protection levels (pl_* are the larger single-fault ones when fault_pl ran).
  double pl_pos_fault_free_m = 0, pl_att_fault_free_deg = 0;
  int fault_subsets = 0;         // single-fault protection levels: subsets re-solved
  std::vector<Match> excluded;   // pairs removed by exclusion (empty: none)
  int subsets_tried = 0;         // exclusion: subsets re-solved
  int exclusion_candidates = 0;  // exclusion: subsets that passed the test
  bool alarm = false;            // the residual test of all the pairs failed (CheckIntegrity)
};

// The test and protection levels of `pairs` at `pose` (no exclusion).
IntegrityResult EvaluateIntegrity(const Intrinsics& K, double pitch_deg,
                                  const std::vector<Eigen::Vector3d>& beacons_tanker,
                                  const std::vector<Eigen::Vector2d>& extracted,
                                  const std::vector<Match>& pairs, const Pose& pose,
                                  const IntegrityOptions& options,
                                  const PointWhitenings* whitenings = nullptr);

// Re-solves the pose from a subset of pairs (returns false when the solver fails).
using SubsetSolver = std::function<bool(const std::vector<Match>& pairs, Pose* pose)>;

// EvaluateIntegrity, then exclusion (when enabled and the test fails): on success *pairs and
// *pose are replaced by the chosen subset and its solution, and `excluded` lists the removed
// pairs. The verdict is the final subset's.
IntegrityResult CheckIntegrity(const Intrinsics& K, double pitch_deg,
                               const std::vector<Eigen::Vector3d>& beacons_tanker,
                               const std::vector<Eigen::Vector2d>& extracted,
                               const IntegrityOptions& options, const SubsetSolver& solve,
                               std::vector<Match>* pairs, Pose* pose,
                               const PointWhitenings* whitenings = nullptr);

// Mirror pairs of the layout: beacons (i, j), i < j, with b_j = (-x_i, y_i, z_i) within 1 cm and
// x_i != 0.
std::vector<std::pair<int, int>> MirrorPairs(const std::vector<Eigen::Vector3d>& beacons_tanker);

}  // namespace mvrp
