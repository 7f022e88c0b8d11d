// The MVRP method (paper §4): per frame, starting from an initial pose (§4.3: GPS/INS prior at
// k = 1, the previous estimate after), repeat
//   steps 1-2  project the beacons with the current estimate (imaging model, §4.1),
//   step 4     match projections to the extracted points (mutual nearest neighbour, matching.h) and
//              eliminate gross errors (T1, T2; gross_error.h),
//   step 5     solve the pose by Levenberg–Marquardt on the reprojection error (lm_pose.h),
// until the pose change of one pass is below `tolerance` (metres and radians, max-norm over the six
// parameters) or `max_iterations` passes. Step 3 (feature extraction) is the caller's: the
// estimator takes the extracted pixels and never sees an image.
//
// Outcome (FrameEstimate::status), under the integrity rule (`integrity`, the default):
//   lost      fewer than min_pairs (3: LM needs N_M >= 3) pairs survive elimination in some pass:
//             the pose is `initial`, carried forward;
//   diverged  the solver failed, or the final reprojection RMS exceeds diverged_rms_px, or the
//             position moved more than diverged_step_m (Euclidean) from `initial`, or any angle
//             more than diverged_step_deg (wrapped): the pose is the solver's (the caller decides
//             what to chain);
//   otherwise the integrity check of estimator/integrity.h at the solution, with exclusion, on the
//   detector's nominal pixel noise sigma_px:
//   ok            the residual test passes and both protection levels are within the alert limits;
//   unchecked     2N - 6 = 0 (three pairs: the fit is exactly determined) or J^T J is singular;
//   inconsistent  the test fails and exclusion found no passing subset;
//   unavailable   the test passes but a protection level exceeds its alert limit.
// The divergence rules apply to the final solution (after any exclusion). With integrity = 0 (the
// paper's rule, for reproducing its Table 3) the status is ok, lost or diverged as above with the
// integrity check skipped and no exclusion; the integrity fields are still filled (no exclusion).
//
// Capture range (tests/estimator/mvrp_test.cc): mutual nearest-neighbour matching needs the
// initial projections within about half a beacon spacing of their images (beacons 2 and 3 are
// 5.4 m apart, ~50 px at contact). Exact points converge from 3 m / 3 deg in any direction at
// pre-contact and 1 m / 1 deg at contact; 5 m along the line of sight with 5 deg converges, 5 m
// across it does not (lost). Limitation: with exactly 3 surviving pairs the fit is exactly
// determined, its RMS is 0 whatever the correspondences: `unchecked` (the paper's rule reports a
// wrong-correspondence solution within the step bounds "ok"); with 4 or more pairs, wrong minima
// can still fit a near-symmetric layout to 1-3 px, which the residual test passes at the
// detector's sigma_px: only a protection level beyond the alert limit keeps such a fit from `ok`.
//
// Default attitude bound, 6 deg: the relative attitude of tanker and receiver changes by far less
// between two frames of a refuelling approach (and the GPS/INS prior is good to ~1 deg), while the
// wrong-correspondence minima seen in the sweep (e.g. fast9-cv+subpix locking onto nacelle edges at
// frame 0, 13 deg off) jump by more. It does not catch a wrong solution that drifts slowly.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "estimator/covariance.h"
#include "estimator/gross_error.h"
#include "estimator/imaging_model.h"
#include "estimator/integrity.h"
#include "estimator/matching.h"

namespace mvrp {

struct MvrpOptions {
  double t1_px = 5.0;              // §4.2 T1
  double t2_percent = 50.0;        // §4.2 T2
  int max_iterations = 20;         // cap on the outer loop of §4 steps 1-5
  double tolerance = 1e-6;         // stop when the pose change (metres; radians) is below this
  int lm_max_iterations = 50;      // Ceres LM iterations per solve
  double diverged_rms_px = 3.0;    // final reprojection RMS above this -> diverged
  double diverged_step_m = 10.0;   // position change from the initial value above this -> diverged
  double diverged_step_deg = 6.0;  // any angle change above this -> diverged (see below)
  // §4.2 step 3 removes every flagged pair, then re-tests (false, the paper). true: remove only the
  // worst flagged pair per pass (see estimator/gross_error.h).
  bool gross_error_worst_only = false;
  // Fewer surviving pairs than this -> lost. 3 is the paper's N_M >= 3; with 3 the fit is exactly
  // determined and cannot be checked (RMS 0), so 4 trades availability for frames that can be.
  int min_pairs = 3;
  // The status rule: true the integrity rule (above), false the paper's.
  bool integrity = true;
  // The residual test, protection levels, exclusion and alert limits (estimator/integrity.h),
  // nested once; its sigma_px is set from the one below (Integrity()).
  IntegrityOptions monitor;
  // The detector's nominal per-axis pixel noise. Not a scene key: the caller sets it from the
  // detector (the detectors' `sigma_px` option, vision/detector.h).
  double sigma_px = 1.0;

  // "" when valid, else the first problem ("expected ... for <key>, got ...").
  std::string Check() const;
  // The integrity options these carry: `monitor` with this sigma_px, exclusion and fault_pl only
  // under the integrity rule.
  IntegrityOptions Integrity() const;
  // Every scene key of the estimator's section, declared once: key, field, range, meaning (the
  // reader SetMvrpOption, Check, MvrpOptionValues and the docs' table all come from it).
  template <class O, class V>
  static void Visit(O& o, V&& v);
};

// The documentation table of the estimator's keys: key | default | range | meaning (Markdown).
std::string MvrpOptionsMarkdown();

// Scene files set options by key (the field names above except sigma_px; booleans as 0/1).
// Returns "" or "expected ..., got ..."; *o is unchanged on error. Integer keys need an integral
// value.
std::string SetMvrpOption(MvrpOptions* o, const std::string& key, double value);
// Every resolved value by key.
std::map<std::string, double> MvrpOptionValues(const MvrpOptions& o);

// kAmbiguous: acquisition (estimator/acquisition.h) found two different poses that both pass the
// residual test (the symmetric layout's mirror): never ok, never chained.
enum class FrameStatus {
  kOk,
  kLost,
  kDiverged,
  kUnchecked,
  kInconsistent,
  kUnavailable,
  kAmbiguous
};
// "ok", "lost", "diverged", "unchecked", "inconsistent", "unavailable", "ambiguous"
const char* ToString(FrameStatus s);
// Whether a solution may start the next frame (the chain's initial value): ok, unavailable and
// unchecked (consistent or uncheckable solutions, as the paper's rule chained them), not lost,
// diverged or inconsistent.
bool UsableAsInitialValue(FrameStatus s);

struct FrameEstimate {
  Pose pose;
  FrameStatus status = FrameStatus::kLost;
  std::vector<Match> pairs;     // final pairs (distance_px: at the last pass's matching), without
                                // those exclusion removed (integrity.excluded)
  std::vector<Match> rejected;  // pairs removed as gross errors in the final pass
  IntegrityResult integrity;    // at `pose` with `pairs` (excluded pairs listed there)
  int iterations = 0;           // outer passes run (== max_iterations: did not settle)
  double reproj_rms_px = 0;     // RMS of the pairs' 2-D reprojection distances at `pose`
  double t_match_ms = 0;        // steps 1-2 and 4 (projection, matching, elimination), all passes
  double t_lm_ms = 0;           // step 5, all passes, and the integrity check with exclusion
};

class MvrpEstimator {
 public:
  MvrpEstimator(const Intrinsics& K, double pitch_deg, std::vector<Eigen::Vector3d> beacons_tanker,
                const MvrpOptions& o);

  // extracted: points from a detector (pixels). initial: §4.3 initial value (GPS/INS prior or
  // previous estimate). frames_since_trusted: how many frames ago `initial` was estimated (1 for
  // the previous frame; more after lost or diverged frames carried it forward); the position step
  // bound is multiplied by it (at most 5 times), since the receiver moved that many frames' worth
  // (the attitude bound is not: see mvrp.cc). A "frame" is one call: with a sparse frame list
  // (--frames 0:70:5) it spans several trajectory frames. Thread-safe.
  // cov: per extracted point, its covariance (px²; vision/point_uncertainty.h): the LM fit, the
  // residual test, the covariance, the protection levels and the exclusion use the whitened
  // residuals (estimator/integrity.h); null or empty: every point has options().sigma_px.
  FrameEstimate Estimate(const std::vector<Eigen::Vector2d>& extracted, const Pose& initial,
                         int frames_since_trusted = 1, const PointCovariances* cov = nullptr) const;
  const MvrpOptions& options() const { return options_; }

 private:
  Intrinsics K_;
  double pitch_deg_;
  std::vector<Eigen::Vector3d> beacons_;
  MvrpOptions options_;
};

// The same final correspondences solved by cv::solvePnP (SOLVEPNP_ITERATIVE, useExtrinsicGuess with
// `initial`), converted back to the paper's (x,y,z,psi,theta,phi). Fills status (same rules as
// Estimate, exclusion re-solving by solvePnP), pairs, integrity, reproj_rms_px and t_lm_ms (the
// solvePnP calls); iterations = 1, no rejections. With cov, the solve is still OpenCV's unweighted
// one; the residual test, covariance and protection levels are the weighted ones at its solution
// (an approximation: the unweighted estimate's covariance is the larger sandwich form).
FrameEstimate SolvePnpEstimate(const Intrinsics& K, double pitch_deg,
                               const std::vector<Eigen::Vector3d>& beacons,
                               const std::vector<Eigen::Vector2d>& extracted,
                               const std::vector<Match>& pairs, const Pose& initial,
                               const MvrpOptions& o, int frames_since_trusted = 1,
                               const PointCovariances* cov = nullptr);

}  // namespace mvrp
