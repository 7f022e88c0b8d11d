// Scoring a chain's frame against the truth: the rows of frames.csv (one per frame, detector and
// estimator) with the detector's measured pixel error, the Cramér–Rao bound at the truth, and the
// integrity columns (protection levels, NEES, HMI, misleading). The truth is used here and only
// here, never by the estimator.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimator/imaging_model.h"
#include "estimator/mvrp.h"
#include "sim/scene/scene.h"
#include "sim/scene/truth.h"

namespace mvrp {

// The two estimators every chain runs on the same correspondences: the MVRP estimator (§4) and
// OpenCV's solvePnP.
enum class EstimatorKind { kMvrp, kSolvePnp };
const char* ToString(EstimatorKind e);  // "mvrp", "solvepnp"

// One row of frames.csv: one frame, one detector, one estimator.
struct FrameRow {
  int frame = 0;
  std::string detector;
  EstimatorKind estimator = EstimatorKind::kMvrp;
  Pose truth, estimate;
  int n_visible = 0, n_extracted = 0, n_miss = 0, n_matched = 0, n_rejected = 0;
  double reproj_rms_px = 0;
  int iterations = 0;
  FrameStatus status = FrameStatus::kLost;
  double t_fe_ms = 0, t_match_ms = 0, t_lm_ms = 0;
  // Squared distances from inlier matched points (within T1 of their beacon's truth) to the truth
  // projection: the detector's measured pixel error, for the Cramér–Rao bound.
  double pixel_err_sq_sum = 0;
  int pixel_err_count = 0;
  // Cramér–Rao standard deviations (m, deg) of the six components at the truth with the visible
  // beacons, for a pixel sigma of 1 px (scale by the measured sigma); 0 when singular.
  Eigen::Matrix<double, 6, 1> crb_unit_sigma = Eigen::Matrix<double, 6, 1>::Zero();
  // Integrity at the estimate (estimator/integrity.h), with the detector's nominal sigma_px.
  double sigma_px = 0;
  bool has_covariance = false;  // sigma, PLs and NEES exist (else written as empty cells)
  Eigen::Matrix<double, 6, 1> sigma = Eigen::Matrix<double, 6, 1>::Zero();  // m, deg
  double chi2 = 0, chi2_threshold = 0;
  int chi2_dof = 0;
  double pl_pos_m = 0, pl_att_deg = 0;
  std::vector<int> excluded;  // beacon indices (0-based, as truth.csv) removed by exclusion
  // Scoring against the truth (the sweep's only, never the estimator's): the Euclidean position
  // error and the Euclidean norm of the wrapped angle errors; NEES = e^T P^-1 e over the six
  // components (chi2(6) when the covariance is right); hmi: `ok` with an error beyond its
  // protection level; misleading: `ok` with an error beyond its alert limit.
  double pos_error_m = 0, att_error_deg = 0, nees = 0;
  bool hmi = false, misleading = false;
  // Acquisition (sim/pipeline/detector_chain.h): whether there is an estimate at all (false: no
  // start and nothing acquired; the estimate and error cells are empty), whether acquisition ran
  // on this frame and whether the estimate came from it, its P3P calls and time.
  bool has_estimate = true;
  bool acquisition_ran = false, acquired = false;
  int acq_hypotheses = 0;
  double t_acq_ms = 0;
  bool alarm = false;  // the residual test of all the pairs failed (before any exclusion)
  // points.csv lines of this chain's frame (the mvrp row only, when asked for: PointsCsvHeader).
  std::string points_csv;
};

// points.csv (`mvrp sweep --points`): every extracted point of every chain with what its
// uncertainty came from and its error against the nearest visible beacon's truth projection
// within T1 (beacon -1 and empty errors when none): the calibration data of scripts/calibrate.py.
const char* PointsCsvHeader();

// The Cramér–Rao standard deviations (unit pixel sigma) at the truth with the visible beacons;
// zero with fewer than 3 or when singular.
Eigen::Matrix<double, 6, 1> CrbUnitSigma(const Scene& scene, const Pose& truth_pose,
                                         const std::vector<BeaconTruth>& truth);

struct SourceFrame;
class DetectorChain;
struct ChainFrame;
// The rows (mvrp, then solvepnp) of one chain's frame, as the sweep writes them, with the
// integrity columns scored against the frame's truth; options: the scene's estimator options (T1
// is the inlier radius of the measured pixel error; the chain's sigma_px replaces theirs).
void AppendFrameRows(const SourceFrame& in, const DetectorChain& chain, const ChainFrame& cf,
                     const MvrpOptions& options, std::vector<FrameRow>* out, bool points = false);

}  // namespace mvrp
