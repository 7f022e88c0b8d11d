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
