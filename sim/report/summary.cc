#include "sim/report/summary.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "estimator/integrity.h"
#include "util/format.h"

namespace mvrp {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  const size_t k = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  if (v.size() % 2) return v[k];
  const double hi = v[k];
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k)));
}

}  // namespace

namespace {

std::string Fmt(const char* fmt, double v) { return Format(fmt, v); }

Eigen::Matrix<double, 6, 1> AbsError(const FrameRow& r) {
  return PoseDifference(r.estimate, r.truth).cwiseAbs();
}

}  // namespace

void SummaryAccumulator::Add(const FrameRow& r) {
  const auto key = std::make_pair(r.detector, r.estimator);
  auto it = index_.find(key);
  if (it == index_.end()) {
    it = index_.emplace(key, rows_.size()).first;
    rows_.push_back(SummaryRow{r.detector, r.estimator});
    groups_.emplace_back();
  }
  SummaryRow& s = rows_[it->second];
  Group& g = groups_[it->second];
  const bool ok = r.status == FrameStatus::kOk;
  ++s.frames;
  s.t_fe_ms += r.t_fe_ms;
  s.t_match_ms += r.t_match_ms;
  s.t_lm_ms += r.t_lm_ms;
  s.n_miss += r.n_miss;
  if (r.has_estimate) {
    s.mean_abs_error += AbsError(r);
    ++g.estimated;
  }
  // Acquisition.
  if (s.first_ok_frame < 0) {
    if (ok) {
      s.first_ok_frame = r.frame;
      s.frames_to_first_ok = s.frames - 1;
    }
  }
  if (s.first_ok_frame >= 0) {
    ++g.after_first_ok;
    g.ok_after += ok;
    if (r.n_visible < 4) {
      if (!g.in_outage) ++s.outages;
      g.in_outage = true;
      g.waiting = false;
    } else if (g.in_outage || g.waiting) {
      if (g.in_outage) g.latency = 0;
      g.in_outage = false;
      g.waiting = !ok;
      if (ok) {
        g.latency_sum += g.latency;
        s.reacq_latency_max = std::max(s.reacq_latency_max, g.latency);
        ++g.recovered;
      }
      ++g.latency;
    }
  }
  s.acquired += r.acquired;
  s.wrong_locks += r.acquired && r.hmi;
  if (r.acquisition_ran) g.t_acq.push_back(r.t_acq_ms);
  s.share_ok += ok;
  s.share_lost += r.status == FrameStatus::kLost;
  s.share_diverged += r.status == FrameStatus::kDiverged;
  s.share_unchecked += r.status == FrameStatus::kUnchecked;
  s.share_inconsistent += r.status == FrameStatus::kInconsistent;
  s.share_unavailable += r.status == FrameStatus::kUnavailable;
  s.ok += ok;
  s.hmi += r.hmi;
  s.misleading += r.misleading;
  s.excluded += !r.excluded.empty();
  if (ok && r.has_covariance) s.mean_nees_ok += r.nees;
  if (r.chi2_dof > 0 && r.has_estimate) {
    ++s.tests;
    s.alarms += r.alarm;
  }
  if (ok && r.has_covariance) {
    if (r.pos_error_m > 0) g.pl_ratio_pos.push_back(r.pl_pos_m / r.pos_error_m);
    if (r.att_error_deg > 0) g.pl_ratio_att.push_back(r.pl_att_deg / r.att_error_deg);
  }
  if (r.has_covariance) {
    s.mean_pl_pos_m += r.pl_pos_m;
    s.mean_pl_att_deg += r.pl_att_deg;
    ++g.pl_n;
  }
  s.sigma_px = r.sigma_px;
  g.err_sq += r.pixel_err_sq_sum;
  g.err_n += r.pixel_err_count;
  g.crb_sum += r.crb_unit_sigma;
}

std::vector<SummaryRow> SummaryAccumulator::Rows() const {
  std::vector<SummaryRow> out = rows_;
  for (size_t i = 0; i < out.size(); ++i) {
    SummaryRow& s = out[i];
    const Group& g = groups_[i];
    const double n = std::max(1, s.frames);
    s.t_fe_ms /= n;
    s.t_match_ms /= n;
    s.t_lm_ms /= n;
    s.n_miss /= n;
    s.mean_abs_error /= std::max(1, g.estimated);
    s.availability_after_first_ok =
        g.after_first_ok > 0 ? static_cast<double>(g.ok_after) / g.after_first_ok : 0.0;
    s.outages_unrecovered = s.outages - g.recovered;
    s.reacq_latency_mean = g.recovered > 0 ? static_cast<double>(g.latency_sum) / g.recovered : 0;
    s.acquisition_runs = static_cast<int>(g.t_acq.size());
    if (!g.t_acq.empty()) {
      std::vector<double> t = g.t_acq;
      std::sort(t.begin(), t.end());
      const auto at = [&](double q) {  // nearest rank
        const size_t k = static_cast<size_t>(std::ceil(q * t.size()));
        return t[std::min(t.size() - 1, k > 0 ? k - 1 : 0)];
      };
      s.t_acq_median_ms = at(0.5);
      s.t_acq_p99_ms = at(0.99);
    }
    s.share_ok /= n;
    s.share_lost /= n;
    s.share_diverged /= n;
    s.share_unchecked /= n;
    s.share_inconsistent /= n;
    s.share_unavailable /= n;
    s.hmi_share = s.ok > 0 ? static_cast<double>(s.hmi) / s.ok : 0.0;
    s.misleading_share = s.ok > 0 ? static_cast<double>(s.misleading) / s.ok : 0.0;
    s.mean_nees_ok /= std::max(1, s.ok);
    if (s.ok > 0) {
      s.nees_band_lo = ChiSquareQuantile(0.025, 6 * s.ok) / s.ok;
      s.nees_band_hi = ChiSquareQuantile(0.975, 6 * s.ok) / s.ok;
    }
    s.alarm_rate = s.tests > 0 ? static_cast<double>(s.alarms) / s.tests : 0.0;
    s.pl_ratio_median_pos = Median(g.pl_ratio_pos);
    s.pl_ratio_median_att = Median(g.pl_ratio_att);
    s.mean_pl_pos_m /= std::max(1, g.pl_n);
    s.mean_pl_att_deg /= std::max(1, g.pl_n);
    // 2-D distances: E[d^2] = 2 sigma^2 for an isotropic per-axis sigma.
    s.pixel_sigma = g.err_n > 0 ? std::sqrt(g.err_sq / (2.0 * g.err_n)) : 0.0;
    // Cramér–Rao: mean over frames of E|e_i| = sqrt(2/pi) * sigma_px * crb_i(1 px).
    s.crb_mean_abs = std::sqrt(2.0 / kPi) * s.pixel_sigma * g.crb_sum / std::max(1, s.frames);
  }
  return out;
}

std::vector<SummaryRow> Summarize(const std::vector<FrameRow>& rows) {
  SummaryAccumulator acc;
  for (const auto& r : rows) acc.Add(r);
  return acc.Rows();
}

namespace {

// Li, Mu, Wang, Peng, Tables 2 and 3.
struct PaperRow {
  const char* detector;
  double t_fe_ms, n_miss, e[6];
};
const PaperRow kPaperRows[] = {{"harris", 93.4, 0.90, {0.01, 0.25, 0.15, 0.15, 0.41, 0.14}},
                               {"susan", 45.3, 0.03, {0.04, 0.49, 0.29, 0.23, 0.53, 0.26}},
                               {"fast", 45.5, 1.72, {0.03, 0.32, 0.17, 0.30, 0.90, 0.24}}};

bool IsPaperScene(const Scene& s) { return s.name == "paper"; }

double FalseAlarm(const Scene& scene) { return EstimatorOptions(scene).monitor.false_alarm; }

}  // namespace

std::string SummaryCsv(const Scene& scene, const std::vector<SummaryRow>& summary) {
  std::string out =
      "detector,estimator,frames,t_fe_ms,t_match_ms,t_lm_ms,n_miss,e_x,e_y,e_z,e_psi,e_theta,e_phi,"
      "share_ok,share_lost,share_diverged,pixel_sigma,crb_x,crb_y,crb_z,crb_psi,crb_theta,crb_"
      "phi,share_unchecked,share_inconsistent,share_unavailable,sigma_px,ok,hmi,hmi_share,"
      "misleading,misleading_share,mean_pl_pos_m,mean_pl_att_deg,mean_nees_ok,excluded_frames,"
      "first_ok_frame,frames_to_first_ok,availability_after_first_ok,outages,outages_"
      "unrecovered,reacq_latency_mean,reacq_latency_max,acquired,wrong_locks,acquisition_runs,"
      "t_acq_median_ms,t_acq_p99_ms,nees_band_lo,nees_band_hi,tests,alarms,alarm_rate,false_"
      "alarm,pl_ratio_median_pos,pl_ratio_median_att\n";
  for (const auto& s : summary) {
    const auto& e = s.mean_abs_error;
    const auto& c = s.crb_mean_abs;
    AppendFormat(
        &out,
        "%s,%s,%d,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.5f,"
        "%.5f,%.5f,%.5f,%.5f,%.5f\n",
        s.detector.c_str(), ToString(s.estimator), s.frames, s.t_fe_ms, s.t_match_ms, s.t_lm_ms,
        s.n_miss, e[0], e[1], e[2], e[3], e[4], e[5], s.share_ok, s.share_lost, s.share_diverged,
        s.pixel_sigma, c[0], c[1], c[2], c[3], c[4], c[5]);
    out.back() = ',';
    AppendFormat(&out, "%.4f,%.4f,%.4f,%.4f,%d,%d,%.5f,%d,%.5f,%.5f,%.5f,%.4f,%d\n",
                 s.share_unchecked, s.share_inconsistent, s.share_unavailable, s.sigma_px, s.ok,
                 s.hmi, s.hmi_share, s.misleading, s.misleading_share, s.mean_pl_pos_m,
                 s.mean_pl_att_deg, s.mean_nees_ok, s.excluded);
    out.back() = ',';
    AppendFormat(&out, "%d,%d,%.4f,%d,%d,%.3f,%d,%d,%d,%d,%.4f,%.4f\n", s.first_ok_frame,
                 s.frames_to_first_ok, s.availability_after_first_ok, s.outages,
                 s.outages_unrecovered, s.reacq_latency_mean, s.reacq_latency_max, s.acquired,
                 s.wrong_locks, s.acquisition_runs, s.t_acq_median_ms, s.t_acq_p99_ms);
    out.back() = ',';
    AppendFormat(&out, "%.3f,%.3f,%d,%d,%.5f,%g,%.3f,%.3f\n", s.nees_band_lo, s.nees_band_hi,
                 s.tests, s.alarms, s.alarm_rate, FalseAlarm(scene), s.pl_ratio_median_pos,
                 s.pl_ratio_median_att);
  }
  if (IsPaperScene(scene))
    for (const auto& p : kPaperRows) {
      AppendFormat(&out,
                   "%s,paper,71,%.4f,,,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,,,,,,,,,,,,,,,,,,,,,,,"
                   ",,,,,,,,,,,,,,,,,,,,\n",
                   p.detector, p.t_fe_ms, p.n_miss, p.e[0], p.e[1], p.e[2], p.e[3], p.e[4], p.e[5]);
    }
  return out;
}

namespace {

// The consistency section of summary.md (issue 20).
void AppendConsistencyMarkdown(const std::vector<SummaryRow>& summary, double false_alarm,
                               std::ostringstream& md) {
  md << "\n## Consistency (estimator/integrity.h)\n\n"
        "NEES over the `ok` frames against its expected 6 and the 95 % band of a mean of that many "
        "chi2(6) values; the residual test's alarms (the test of all the pairs failed, before any "
        "exclusion) among the frames with a test, against the design rate "
     << Fmt("%g", false_alarm)
     << "; the median over the `ok` frames of the protection level over the true error.\n\n"
        "| detector | estimator | ok | NEES | 95 % band | alarms | rate | PL/error pos | "
        "PL/error att |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : summary)
    md << "| " << s.detector << " | " << ToString(s.estimator) << " | " << s.ok << " | "
       << Fmt("%.2f", s.mean_nees_ok) << " | " << Fmt("%.2f", s.nees_band_lo) << "–"
       << Fmt("%.2f", s.nees_band_hi) << " | " << s.alarms << " of " << s.tests << " | "
       << Fmt("%.4f", s.alarm_rate) << " | " << Fmt("%.1f", s.pl_ratio_median_pos) << " | "
       << Fmt("%.1f", s.pl_ratio_median_att) << " |\n";
}

// The acquisition section of summary.md.
void AppendAcquisitionMarkdown(const std::vector<SummaryRow>& summary, std::ostringstream& md) {
  md << "\n## Acquisition (estimator/acquisition.h)\n\n"
        "First ok: the frame of the first `ok` fix (frames before it). Availability after it: the "
        "`ok` share from that frame on. Outages: stretches of frames with fewer than four visible "
        "beacons after the first fix; re-acquisition latency: frames from the first frame with "
        "four again to the next `ok` (mean, max; never: outages not recovered). Wrong locks: HMI "
        "among the acquired frames. Acquisition time over the frames it ran on.\n\n"
        "| detector | estimator | first ok | avail. after | outages | latency mean | latency max "
        "| never | acquired | wrong locks | runs | t_acq median (ms) | t_acq p99 (ms) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : summary) {
    md << "| " << s.detector << " | " << ToString(s.estimator) << " | ";
    if (s.first_ok_frame >= 0)
      md << s.first_ok_frame << " (" << s.frames_to_first_ok << ")";
    else
      md << "none";
    md << " | " << Fmt("%.1f%%", 100 * s.availability_after_first_ok) << " | " << s.outages << " | "
       << Fmt("%.1f", s.reacq_latency_mean) << " | " << s.reacq_latency_max << " | "
       << s.outages_unrecovered << " | " << s.acquired << " | " << s.wrong_locks << " | "
       << s.acquisition_runs << " | " << Fmt("%.2f", s.t_acq_median_ms) << " | "
       << Fmt("%.2f", s.t_acq_p99_ms) << " |\n";
  }
}

}  // namespace

std::string SummaryMarkdown(const Scene& scene, const std::vector<SummaryRow>& summary) {
  const bool paper = IsPaperScene(scene);
  std::ostringstream md;
  int frames = 0;
  if (!summary.empty()) frames = summary.front().frames;
  md << "# Sweep of " << scene.name << " (" << frames << " frames)\n\n";
  md << "## Table 2: time of feature extraction\n\n| detector | t_FE (ms) | t_match (ms) | t_LM "
        "mvrp (ms) |\n|---|---|---|---|\n";
  for (const auto& s : summary)
    if (s.estimator == EstimatorKind::kMvrp)
      md << "| " << s.detector << " | " << Fmt("%.2f", s.t_fe_ms) << " | "
         << Fmt("%.3f", s.t_match_ms) << " | " << Fmt("%.3f", s.t_lm_ms) << " |\n";
  if (paper)
    for (const auto& p : kPaperRows)
      md << "| " << p.detector << " (paper) | " << Fmt("%.1f", p.t_fe_ms) << " | | |\n";
  md << "\n## Table 3: accuracy (mean over frames)\n\n"
        "| detector | estimator | N_miss | e_x (m) | e_y (m) | e_z (m) | e_psi (°) | e_theta (°) | "
        "e_phi (°) | ok | lost | diverged |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : summary) {
    md << "| " << s.detector << " | " << ToString(s.estimator) << " | " << Fmt("%.2f", s.n_miss);
    for (int i = 0; i < 6; ++i) md << " | " << Fmt("%.3f", s.mean_abs_error[i]);
    md << " | " << Fmt("%.0f%%", 100 * s.share_ok) << " | " << Fmt("%.0f%%", 100 * s.share_lost)
       << " | " << Fmt("%.0f%%", 100 * s.share_diverged) << " |\n";
  }
  if (paper)
    for (const auto& p : kPaperRows) {
      md << "| " << p.detector << " | paper | " << Fmt("%.2f", p.n_miss);
      for (int i = 0; i < 6; ++i) md << " | " << Fmt("%.2f", p.e[i]);
      md << " | | | |\n";
    }
  md << "\n## Integrity (estimator/integrity.h; scored against the truth)\n\n"
        "Availability is the share of `ok` frames. HMI: `ok` with the true error beyond its "
        "protection level; misleading: `ok` with the true error beyond the alert limit (shares of "
        "the `ok` frames). Mean PL over the frames with a covariance; NEES over the `ok` frames "
        "(6 when the covariance is right).\n\n"
        "| detector | estimator | σ_px | ok | unchecked | inconsistent | unavailable | lost | "
        "diverged | HMI | misleading | PL pos (m) | PL att (°) | NEES | excl. |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : summary) {
    md << "| " << s.detector << " | " << ToString(s.estimator) << " | " << Fmt("%.2f", s.sigma_px);
    for (double share : {s.share_ok, s.share_unchecked, s.share_inconsistent, s.share_unavailable,
                         s.share_lost, s.share_diverged})
      md << " | " << Fmt("%.0f%%", 100 * share);
    md << " | " << s.hmi << " (" << Fmt("%.2f%%", 100 * s.hmi_share) << ") | " << s.misleading
       << " (" << Fmt("%.1f%%", 100 * s.misleading_share) << ") | " << Fmt("%.3f", s.mean_pl_pos_m)
       << " | " << Fmt("%.3f", s.mean_pl_att_deg) << " | " << Fmt("%.1f", s.mean_nees_ok) << " | "
       << s.excluded << " |\n";
  }
  AppendConsistencyMarkdown(summary, FalseAlarm(scene), md);
  AppendAcquisitionMarkdown(summary, md);
  md << "\n## Cramér–Rao bound at each detector's measured pixel error\n\n"
        "Mean over frames of sqrt(2/pi)·sigma_i, the expected |e| of an efficient estimator, where "
        "sigma_i comes from (JᵀJ)⁻¹σ² at the truth with the visible beacons and σ is the "
        "detector's "
        "per-axis pixel error (RMS of its inlier matched points against the truth projections).\n\n"
        "| detector | σ (px) | x (m) | y (m) | z (m) | psi (°) | theta (°) | phi (°) "
        "|\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : summary) {
    if (s.estimator != EstimatorKind::kMvrp) continue;
    md << "| " << s.detector << " | " << Fmt("%.3f", s.pixel_sigma);
    for (int i = 0; i < 6; ++i) md << " | " << Fmt("%.4f", s.crb_mean_abs[i]);
    md << " |\n";
  }
  return md.str();
}

std::string SummaryCsv(const Scene& scene, const std::vector<FrameRow>& rows) {
  return SummaryCsv(scene, Summarize(rows));
}

std::string SummaryMarkdown(const Scene& scene, const std::vector<FrameRow>& rows) {
  return SummaryMarkdown(scene, Summarize(rows));
}

}  // namespace mvrp
