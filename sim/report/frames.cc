#include "sim/report/frames.h"
#include "util/text.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "util/format.h"

namespace mvrp {

const char* FramesCsvHeader() {
  return "frame,detector,estimator,x,y,z,psi,theta,phi,x_est,y_est,z_est,psi_est,theta_est,phi_est,"
         "n_visible,n_extracted,n_miss,n_matched,n_rejected,reproj_rms_px,iterations,status,sigma_"
         "px,"
         "sigma_x,sigma_y,sigma_z,sigma_psi,sigma_theta,sigma_phi,chi2,chi2_dof,chi2_threshold,"
         "pl_pos_m,pl_att_deg,excluded,pos_error_m,att_error_deg,nees,hmi,misleading,acquisition,"
         "acq_hypotheses,t_fe_ms,t_match_ms,t_lm_ms,t_acq_ms\n";
}

void AppendFramesCsvRow(const FrameRow& r, std::string* out) {
  // Rounded to the printed precision (+ 0.0 turns -0 into 0) so that "-0.000000" never appears.
  auto clean = [](Eigen::Matrix<double, 6, 1> v, double scale) {
    for (int i = 0; i < 6; ++i) v[i] = std::round(v[i] * scale) / scale + 0.0;
    return v;
  };

  const auto t = clean(r.truth.Vector(), 1e4), e = clean(r.estimate.Vector(), 1e6);
  AppendFormat(out, "%d,%s,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,", r.frame, r.detector.c_str(),
               ToString(r.estimator), t[0], t[1], t[2], t[3], t[4], t[5]);
  // No estimate at all (no prior, nothing acquired yet): empty cells.
  if (r.has_estimate)
    AppendFormat(out, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,", e[0], e[1], e[2], e[3], e[4], e[5]);
  else
    *out += ",,,,,,";
  AppendFormat(out, "%d,%d,%d,%d,%d,%.4f,%d,%s,", r.n_visible, r.n_extracted, r.n_miss, r.n_matched,
               r.n_rejected, r.reproj_rms_px, r.iterations, ToString(r.status));
  // Integrity; the covariance's cells are empty without one.
  const auto sd = clean(r.sigma, 1e6);
  AppendFormat(out, "%.4f,", r.sigma_px);
  if (r.has_covariance)
    AppendFormat(out, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,", sd[0], sd[1], sd[2], sd[3], sd[4], sd[5]);
  else
    *out += ",,,,,,";
  AppendFormat(out, "%.4f,%d,%.4f,", r.chi2, r.chi2_dof, r.chi2_threshold);
  if (r.has_covariance)
    AppendFormat(out, "%.6f,%.6f,", r.pl_pos_m, r.pl_att_deg);
  else
    *out += ",,";
  for (size_t i = 0; i < r.excluded.size(); ++i) AppendFormat(out, i ? ";%d" : "%d", r.excluded[i]);
  if (r.has_estimate)
    AppendFormat(out, ",%.6f,%.6f,", r.pos_error_m + 0.0, r.att_error_deg + 0.0);
  else
    *out += ",,,";
  if (r.has_covariance) AppendFormat(out, "%.4f", r.nees);
  AppendFormat(out, ",%d,%d,%s,%d", r.hmi ? 1 : 0, r.misleading ? 1 : 0,
               r.acquired          ? "acquired"
               : r.acquisition_ran ? "tried"
                                   : "none",
               r.acq_hypotheses);
  // Timings last (measurements, not results).
  AppendFormat(out, ",%.4f,%.4f,%.4f,%.4f\n", r.t_fe_ms, r.t_match_ms, r.t_lm_ms, r.t_acq_ms);
}

std::string FramesCsv(const std::vector<FrameRow>& rows) {
  std::string out = FramesCsvHeader();
  for (const auto& r : rows) AppendFramesCsvRow(r, &out);
  return out;
}

const char* TumHeader() {
  return "# t tx ty tz qx qy qz qw  (tanker in the UAV frame; t = frame index)\n";
}

void AppendTumLine(int frame, const Pose& p, std::string* out) {
  const Eigen::Quaterniond q(Eigen::Matrix3d(UavFromTanker(p).block<3, 3>(0, 0)));
  AppendFormat(out, "%d %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", frame, p.x, p.y, p.z, q.x(), q.y(),
               q.z(), q.w());
}

std::string TumTrajectory(const std::vector<FrameRow>& rows, const std::string& detector,
                          EstimatorKind estimator) {
  std::string out = TumHeader();
  int last_frame = -1;
  for (const auto& r : rows) {
    const bool truth = detector.empty();
    if (truth ? r.frame == last_frame : (r.detector != detector || r.estimator != estimator))
      continue;
    last_frame = r.frame;
    if (!truth && !r.has_estimate) continue;  // no pose to write
    AppendTumLine(r.frame, truth ? r.truth : r.estimate, &out);
  }
  return out;
}

CsvColumnFilter::CsvColumnFilter(const std::string& header, const std::vector<std::string>& drop) {
  std::stringstream ss(header);
  for (std::string x; std::getline(ss, x, ',');)
    keep_.push_back(std::find(drop.begin(), drop.end(), x) == drop.end());
}

std::string CsvColumnFilter::Apply(const std::string& lines) const {
  std::istringstream in(lines);
  std::string line, out;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string o;
    size_t i = 0;
    for (std::string x; std::getline(ss, x, ','); ++i)
      if (i >= keep_.size() || keep_[i]) o += (o.empty() ? "" : ",") + x;
    out += o + "\n";
  }
  return out;
}

const std::vector<std::string>& TruthColumns() {
  static const std::vector<std::string> kColumns = {"x",     "y",   "z",         "psi",
                                                    "theta", "phi", "n_visible", "n_miss"};
  return kColumns;
}

std::string EstimatesCsv(const std::vector<FrameRow>& rows) {
  const std::string frames = FramesCsv(rows);
  return CsvColumnFilter(frames.substr(0, frames.find('\n')), TruthColumns()).Apply(frames);
}

const char* InputsCsvHeader() { return "frame,image,read,reason\n"; }

void AppendInputsCsvRow(int frame, const std::string& name, const std::string& bad,
                        std::string* out) {
  std::string reason = bad;
  std::replace(reason.begin(), reason.end(), ',', ';');
  *out += std::to_string(frame) + "," + CsvField(name) + "," + (bad.empty() ? "1" : "0") + "," +
          CsvField(reason) + "\n";
}

}  // namespace mvrp
