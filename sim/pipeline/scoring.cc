#include "sim/pipeline/scoring.h"

#include "estimator/covariance.h"
#include "sim/pipeline/detector_chain.h"
#include "sim/pipeline/frame_source.h"
#include "util/format.h"

namespace mvrp {

const char* ToString(EstimatorKind e) { return e == EstimatorKind::kMvrp ? "mvrp" : "solvepnp"; }

Eigen::Matrix<double, 6, 1> CrbUnitSigma(const Scene& scene, const Pose& truth_pose,
                                         const std::vector<BeaconTruth>& truth) {
  std::vector<Eigen::Vector3d> visible_beacons;
  for (size_t b = 0; b < truth.size(); ++b)
    if (truth[b].visible) visible_beacons.push_back(scene.beacons[b]);
  Eigen::Matrix<double, 6, 6> cov;
  if (visible_beacons.size() >= 3 &&
      PoseCovariance(scene.intrinsics, scene.pitch_deg, visible_beacons, truth_pose, 1.0, &cov))
    return cov.diagonal().cwiseMax(0.0).cwiseSqrt();
  return Eigen::Matrix<double, 6, 1>::Zero();
}

namespace {

// The integrity columns of a row and their scoring against its truth (sweep.h FrameRow).
void ScoreIntegrity(const FrameEstimate& e, const MvrpOptions& o, FrameRow* r) {
  const IntegrityResult& in = e.integrity;
  r->sigma_px = o.sigma_px;
  r->has_covariance = in.has_covariance;
  r->sigma = in.sigma;
  r->chi2 = in.chi2;
  r->chi2_threshold = in.chi2_threshold;
  r->chi2_dof = in.dof;
  r->pl_pos_m = in.pl_pos_m;
  r->pl_att_deg = in.pl_att_deg;
  r->excluded.clear();
  for (const Match& m : in.excluded) r->excluded.push_back(m.beacon);
  const Eigen::Matrix<double, 6, 1> err = PoseDifference(r->estimate, r->truth);
  r->pos_error_m = err.head<3>().norm();
  r->att_error_deg = err.tail<3>().norm();
  r->nees = 0;
  if (in.has_covariance) r->nees = err.dot(in.cov.ldlt().solve(err));
  const bool ok = e.status == FrameStatus::kOk;
  r->hmi =
      ok && in.has_covariance && (r->pos_error_m > in.pl_pos_m || r->att_error_deg > in.pl_att_deg);
  r->misleading = ok && (r->pos_error_m > o.monitor.alert_limit_m ||
                         r->att_error_deg > o.monitor.alert_limit_deg);
}

// The rows (mvrp, then solvepnp) of one chain's frame.
}  // namespace

const char* PointsCsvHeader() {
  return "frame,detector,point,u,v,cov_uu,cov_uv,cov_vv,fit_uu,fit_uv,fit_vv,fit_excess,"
         "radius_px,contrast_dn,noise_dn,beacon,err_u,err_v,paired\n";
}

namespace {

void AppendPointsCsv(const SourceFrame& in, const DetectorChain& chain, const ChainFrame& cf,
                     double t1, std::string* out) {
  std::vector<int> paired(cf.extracted.size(), -1);
  for (const auto& m : cf.mvrp.pairs) paired[m.point] = m.beacon;
  for (size_t i = 0; i < cf.extracted.size(); ++i) {
    const Eigen::Vector2d& uv = cf.extracted[i];
    int beacon = -1;
    double best = t1 * t1;
    for (size_t b = 0; b < in.truth.size(); ++b) {
      if (!in.truth[b].visible) continue;
      const double d2 = (uv - in.truth[b].uv).squaredNorm();
      if (d2 <= best) best = d2, beacon = static_cast<int>(b);
    }
    const Eigen::Matrix2d c = i < cf.point_cov.size() ? cf.point_cov[i] : Eigen::Matrix2d::Zero();
    FeaturePoint fp;
    if (i < cf.features.size()) fp = cf.features[i];
    AppendFormat(out, "%d,%s,%zu,%.4f,%.4f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.4f,%.3f,%.1f,%.3f,%d,",
                 in.index, chain.name().c_str(), i, uv.x(), uv.y(), c(0, 0), c(0, 1), c(1, 1),
                 fp.fit_uu, fp.fit_uv, fp.fit_vv, fp.fit_excess, fp.light_radius_px,
                 fp.light_contrast, cf.noise_dn, beacon);
    if (beacon >= 0)
      AppendFormat(out, "%.4f,%.4f", uv.x() - in.truth[beacon].uv.x(),
                   uv.y() - in.truth[beacon].uv.y());
    else
      out->append(",");
    AppendFormat(out, ",%d\n", paired[i]);
  }
}

}  // namespace

void AppendFrameRows(const SourceFrame& in, const DetectorChain& chain, const ChainFrame& cf,
                     const MvrpOptions& base_options, std::vector<FrameRow>* out, bool points) {
  const double t1 = base_options.t1_px;
  MvrpOptions options = base_options;
  options.sigma_px = chain.sigma_px();
  // The detector's pixel error: inlier pairs (within T1 of their beacon's truth projection).
  double err_sq = 0;
  int err_n = 0;
  for (const auto& m : cf.mvrp.pairs) {
    if (!in.truth[m.beacon].visible) continue;
    const double d2 = (cf.extracted[m.point] - in.truth[m.beacon].uv).squaredNorm();
    if (d2 <= t1 * t1) {
      err_sq += d2;
      ++err_n;
    }
  }
  for (const FrameEstimate* e : {&cf.mvrp, &cf.pnp}) {
    FrameRow r;
    r.frame = in.index;
    r.detector = chain.name();
    r.estimator = e == &cf.mvrp ? EstimatorKind::kMvrp : EstimatorKind::kSolvePnp;
    r.truth = in.truth_pose;  // zero without truth
    r.estimate = e->pose;
    r.n_visible = cf.n_visible;
    r.n_extracted = static_cast<int>(cf.extracted.size());
    r.n_miss = cf.n_miss;
    r.n_matched = static_cast<int>(e->pairs.size());
    r.n_rejected = static_cast<int>(cf.mvrp.rejected.size());
    r.reproj_rms_px = e->reproj_rms_px;
    r.iterations = e->iterations;
    r.status = e->status;
    r.t_fe_ms = cf.t_fe_ms;
    r.t_match_ms = cf.mvrp.t_match_ms;
    r.t_lm_ms = e->t_lm_ms;
    r.pixel_err_sq_sum = err_sq;
    r.pixel_err_count = err_n;
    r.crb_unit_sigma = in.crb;
    r.has_estimate = cf.has_estimate;
    r.acquisition_ran = cf.acquisition_ran;
    r.acquired = cf.acquired;
    r.acq_hypotheses = cf.acq_hypotheses;
    r.t_acq_ms = cf.t_acq_ms;
    r.alarm = e->integrity.alarm;
    if (points && e == &cf.mvrp) AppendPointsCsv(in, chain, cf, t1, &r.points_csv);
    ScoreIntegrity(*e, options, &r);
    out->push_back(std::move(r));
  }
}

}  // namespace mvrp
