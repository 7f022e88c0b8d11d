// The sweep's summary: per detector and estimator, the means of the paper's Tables 2 and 3, the
// integrity shares and the Cramér–Rao bound at the measured pixel error (summary.csv, summary.md).
#pragma once

#include <string>
#include <vector>

#include <map>
#include <utility>

#include "sim/pipeline/scoring.h"
#include "sim/scene/scene.h"

namespace mvrp {

// Per detector and estimator: the means the paper's Tables 2 and 3 report.
struct SummaryRow {
  std::string detector;
  EstimatorKind estimator = EstimatorKind::kMvrp;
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
  // Acquisition (sim/pipeline/detector_chain.h), in frames of the sweep (rows, in order):
  // first_ok_frame: the frame number of the first `ok` (-1: none) and frames_to_first_ok the
  // frames before it; availability_after_first_ok: the ok share from it on; an outage is a stretch
  // of frames with fewer than four visible beacons after a first `ok`: the re-acquisition latency
  // is the frames from the first frame with four again to the next `ok` (mean, max; outages never
  // recovered counted apart); acquired frames and the wrong locks among them (HMI), the median
  // and 99th percentile of the acquisition time over the frames it ran on.
  int first_ok_frame = -1, frames_to_first_ok = -1;
  double availability_after_first_ok = 0;
  int outages = 0, outages_unrecovered = 0;
  double reacq_latency_mean = 0;
  int reacq_latency_max = 0;
  int acquired = 0, wrong_locks = 0, acquisition_runs = 0;
  double t_acq_median_ms = 0, t_acq_p99_ms = 0;
  // Consistency (issue 20): the mean NEES of the `ok` frames against its expected value 6 and the
  // central 95 % band of a mean of `ok` independent chi2(6) values (chi2inv_{6n}(0.025, 0.975) / n;
  // consecutive frames are correlated, so the band is narrower than the sweep supports:
  // scripts/consistency.py uses the effective sample size); the
  // residual test's alarms (the test of all the pairs failed) among the frames with a test
  // (dof > 0), against the design rate false_alarm; the median over the `ok` frames of the
  // protection level over the true error (position and attitude; errors of 0 left out).
  double nees_band_lo = 0, nees_band_hi = 0;
  int tests = 0, alarms = 0;
  double alarm_rate = 0;
  double pl_ratio_median_pos = 0, pl_ratio_median_att = 0;
};
// Rows added one at a time (a streamed run keeps only this); Rows() gives the means so far, in the
// order the (detector, estimator) pairs first came.
class SummaryAccumulator {
 public:
  void Add(const FrameRow& row);
  std::vector<SummaryRow> Rows() const;

 private:
  struct Group {
    double err_sq = 0, err_n = 0;
    int pl_n = 0;  // rows with a covariance
    Eigen::Matrix<double, 6, 1> crb_sum = Eigen::Matrix<double, 6, 1>::Zero();
    int estimated = 0;  // rows with an estimate (the error means' count)
    int after_first_ok = 0, ok_after = 0;
    bool in_outage = false, waiting = false;  // an outage; its end seen, no ok yet
    int latency = 0, latency_sum = 0, recovered = 0;
    std::vector<double> t_acq;
    std::vector<double> pl_ratio_pos, pl_ratio_att;  // over the ok frames
  };
  std::vector<SummaryRow> rows_;
  std::vector<Group> groups_;
  std::map<std::pair<std::string, EstimatorKind>, size_t> index_;
};
std::vector<SummaryRow> Summarize(const std::vector<FrameRow>& rows);
std::string SummaryCsv(const Scene& scene, const std::vector<SummaryRow>& summary);
std::string SummaryMarkdown(const Scene& scene, const std::vector<SummaryRow>& summary);
std::string SummaryCsv(const Scene& scene, const std::vector<FrameRow>& rows);
std::string SummaryMarkdown(const Scene& scene, const std::vector<FrameRow>& rows);

}  // namespace mvrp
