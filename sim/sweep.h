// The trajectory sweep (the paper's §5 comparison): render each frame once, run every chosen
// detector on its V channel and the MVRP estimator on the points, frame by frame along the
// trajectory, each detector keeping its own estimate chain (§4.3: frame 0 starts from the GPS/INS
// prior, later frames from the previous estimate). Each detector's final correspondences are also
// solved by solvePnP for comparison.
//
// Besides the vision registry, two references computed from the truth: `oracle` (the exact
// projections of the visible beacons) and `oracle-int` (the same rounded to whole pixels). They
// separate the error the detector adds from the error the estimator adds.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <memory>
#include <opencv2/core.hpp>

#include "estimator/imaging_model.h"
#include "estimator/mvrp.h"
#include "sim/scene.h"
#include "sim/truth.h"

namespace mvrp {

struct SweepConfig {
  std::vector<std::string> detectors = {"harris", "susan", "fast"};
  std::vector<int> frames;  // frame indices in order; empty = all
  // Called as frames complete with (frames done, frames total); may be empty.
  std::function<void(int, int)> progress;
  // Threads for the detector chains (each chain stays on one thread at a time, in frame order,
  // so the results do not depend on it); with more than 1 the next frames are rendered meanwhile.
  int jobs = 1;
};

// One row of frames.csv: one frame, one detector, one estimator.
struct FrameRow {
  int frame = 0;
  std::string detector, estimator;  // estimator: "mvrp" or "solvepnp"
  Pose truth, estimate;
  int n_visible = 0, n_extracted = 0, n_miss = 0, n_matched = 0, n_rejected = 0;
  double reproj_rms_px = 0;
  int iterations = 0;
  std::string status;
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
  std::string
      excluded;  // beacon indices (0-based, as truth.csv) removed by exclusion, ';'-separated
  // Scoring against the truth (the sweep's only, never the estimator's): the Euclidean position
  // error and the Euclidean norm of the wrapped angle errors; NEES = e^T P^-1 e over the six
  // components (chi2(6) when the covariance is right); hmi: `ok` with an error beyond its
  // protection level; misleading: `ok` with an error beyond its alert limit.
  double pos_error_m = 0, att_error_deg = 0, nees = 0;
  bool hmi = false, misleading = false;
};

struct SweepResult {
  std::vector<FrameRow> rows;  // frame-major, then detector, then estimator
  std::string truth_csv;       // as `mvrp render --all` writes it (visible column)
  std::string context;         // GL renderer description
};

// The §4.3 prior for the first frame: truth plus the scene's seeded GPS/INS noise.
Pose PriorPose(const Scene& scene, const Pose& truth);

// One detector's pipeline along the trajectory: feature extraction on the V channel (step 3), then
// the MVRP estimator (steps 1-2, 4, 5) from the chain's initial value, and solvePnP on the same
// final correspondences. The chain continues from an estimate UsableAsInitialValue
// (estimator/mvrp.h: ok, unavailable, unchecked); a lost, diverged or inconsistent frame carries
// its initial value forward. Under the paper's rule (estimator.integrity: 0) that is `ok`, as
// before. The estimator gets the detector's nominal sigma_px (vision/detector.h; oracle 0.01 px,
// oracle-int 1/sqrt(12) px, the rounding's). Used by the sweep and the viewer.
class DetectorChain {
 public:
  struct Frame {
    std::vector<Eigen::Vector2d> extracted;  // the detector's points (or the oracle's)
    Pose initial;                            // the estimate chain's value going in
    FrameEstimate mvrp, pnp;
    int n_visible = 0, n_miss = 0;
    double t_fe_ms = 0;
  };
  // nullptr and *error when the detector name or its parameters are invalid. The scene is
  // referenced, not copied: it must outlive the chain.
  static std::unique_ptr<DetectorChain> Create(const Scene& scene, const std::string& name,
                                               const Pose& prior, std::string* error);
  // A chain named `name` whose points come from outside (an external detector's CSV, a recorded
  // frame's detections after undistortion): StepPoints feeds them; Step gives it no points.
  static std::unique_ptr<DetectorChain> CreateExternal(const Scene& scene, const std::string& name,
                                                       const Pose& prior);
  ~DetectorChain();
  // Runs one frame: v is the frame's V channel, truth its beacons' truth (for the oracles and
  // N_miss).
  const Frame& Step(const cv::Mat& v, const std::vector<BeaconTruth>& truth);
  // The same on given points (pixels); t_fe_ms is reported as the extraction time.
  const Frame& StepPoints(const std::vector<Eigen::Vector2d>& points,
                          const std::vector<BeaconTruth>& truth, double t_fe_ms = 0);
  const std::string& name() const { return name_; }
  // The nominal pixel noise the chain's estimator uses.
  double sigma_px() const;

 private:
  struct Impl;
  DetectorChain() = default;
  std::string name_;
  std::unique_ptr<Impl> impl_;
  Frame frame_;
};

// One frame as every chain sees it: its index, truth pose, beacon truth, V channel, and the
// Cramér–Rao bound (unit pixel sigma) with the visible beacons, shared by all chains.
struct FrameInput {
  int frame = 0;
  Pose truth_pose;
  std::vector<BeaconTruth> truth;
  cv::Mat v;
  Eigen::Matrix<double, 6, 1> crb = Eigen::Matrix<double, 6, 1>::Zero();
};
// The Cramér–Rao standard deviations (unit pixel sigma) at the truth with the visible beacons;
// zero with fewer than 3 or when singular.
Eigen::Matrix<double, 6, 1> CrbUnitSigma(const Scene& scene, const Pose& truth_pose,
                                         const std::vector<BeaconTruth>& truth);
// The rows (mvrp, then solvepnp) of one chain's frame, as the sweep writes them, with the
// integrity columns scored against the truth; options: the scene's estimator options (T1 is the
// inlier radius of the measured pixel error; the chain's sigma_px replaces theirs).
void AppendFrameRows(const FrameInput& in, const DetectorChain& chain,
                     const DetectorChain::Frame& cf, const MvrpOptions& options,
                     std::vector<FrameRow>* out);

// Names `--detectors all` expands to: the vision registry (paper's first) and the oracles.
std::vector<std::string> AllDetectorNames();
// Parses "a,b,c" or "all"; "" and *names on success, else the error.
std::string ParseDetectorList(const std::string& text, std::vector<std::string>* names);
// Parses "START:END[:STEP]" (inclusive) or "i,j,k" against n frames.
std::string ParseFrameRange(const std::string& text, int n, std::vector<int>* frames);

// The default of `mvrp sweep --jobs`: the number of cores.
int DefaultJobs();

// Runs the sweep in memory. "" on success, else a one-line error.
std::string RunSweep(const Scene& scene, const SweepConfig& config, SweepResult* result);

// Output formatting.
std::string FramesCsv(const std::vector<FrameRow>& rows);
std::string SummaryCsv(const Scene& scene, const std::vector<FrameRow>& rows);
std::string SummaryMarkdown(const Scene& scene, const std::vector<FrameRow>& rows);
// TUM trajectory (t tx ty tz qx qy qz qw) of one detector's estimator, or of the truth when
// detector is empty; t = frame index.
std::string TumTrajectory(const std::vector<FrameRow>& rows, const std::string& detector,
                          const std::string& estimator);

// Per detector and estimator: the means the paper's Tables 2 and 3 report.
struct SummaryRow {
  std::string detector, estimator;
  int frames = 0;
  double t_fe_ms = 0, t_match_ms = 0, t_lm_ms = 0, n_miss = 0;
  Eigen::Matrix<double, 6, 1> mean_abs_error = Eigen::Matrix<double, 6, 1>::Zero();
  double share_ok = 0, share_lost = 0, share_diverged = 0;
  double pixel_sigma = 0;  // measured per-axis pixel error of the detector's inlier points
  Eigen::Matrix<double, 6, 1> crb_mean_abs = Eigen::Matrix<double, 6, 1>::Zero();
  // Integrity: shares of the other statuses, HMI and misleading counts (and their share of the
  // `ok` frames, 0 without any), the mean protection levels over the frames with a covariance, the
  // mean NEES over the `ok` frames, and the frames with an exclusion.
  double share_unchecked = 0, share_inconsistent = 0, share_unavailable = 0;
  int ok = 0, hmi = 0, misleading = 0, excluded = 0;
  double hmi_share = 0, misleading_share = 0;
  double mean_pl_pos_m = 0, mean_pl_att_deg = 0, mean_nees_ok = 0;
  double sigma_px = 0;
};
std::vector<SummaryRow> Summarize(const std::vector<FrameRow>& rows);

}  // namespace mvrp
