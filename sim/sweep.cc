#include "sim/sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <thread>

#include "estimator/covariance.h"
#include "sim/format.h"
#include "sim/output.h"
#include "sim/scene_renderer.h"
#include "sim/truth.h"
#include "vision/detector.h"
#include "vision/v_channel.h"

namespace mvrp {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

const char* kOracle = "oracle";
const char* kOracleInt = "oracle-int";
// The oracles' nominal pixel noise: exact projections (tiny, not zero: the test divides by it) and
// whole-pixel rounding (uniform on a pixel: 1/sqrt(12) px per axis).
constexpr double kOracleSigmaPx = 0.01;
const double kOracleIntSigmaPx = 1.0 / std::sqrt(12.0);

}  // namespace

Pose PriorPose(const Scene& scene, const Pose& truth) {
  std::mt19937_64 rng(scene.prior.seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, 6, 1> v = truth.Vector();
  for (int i = 0; i < 6; ++i) v[i] += scene.prior.sigma[i] * n(rng);
  return Pose::FromVector(v);
}

struct DetectorChain::Impl {
  const Scene* scene = nullptr;
  MvrpOptions options;
  std::unique_ptr<MvrpEstimator> estimator;
  std::unique_ptr<Detector> detector;  // null for the oracles
  Pose next_initial;
  int frames_since_trusted = 1;  // frames since next_initial was estimated
  std::vector<FeaturePoint> points;
  bool external = false;                                // CreateExternal
  const std::vector<Eigen::Vector2d>* given = nullptr;  // StepPoints
};

DetectorChain::~DetectorChain() = default;

double DetectorChain::sigma_px() const { return impl_->options.sigma_px; }

std::unique_ptr<DetectorChain> DetectorChain::Create(const Scene& scene, const std::string& name,
                                                     const Pose& prior, std::string* error) {
  std::unique_ptr<DetectorChain> c(new DetectorChain);
  c->name_ = name;
  c->impl_ = std::make_unique<Impl>();
  Impl& m = *c->impl_;
  m.scene = &scene;
  m.options = EstimatorOptions(scene);
  m.options.sigma_px = name == kOracle ? kOracleSigmaPx : kOracleIntSigmaPx;
  m.next_initial = prior;
  if (name != kOracle && name != kOracleInt) {
    std::string err, bad_key;
    m.detector = CreateDetector(name, DetectorParamsFor(scene, name), &err, &bad_key);
    if (!m.detector) {
      *error = "detector " + name + ": " + (bad_key.empty() ? "" : bad_key + ": ") + err;
      return nullptr;
    }
    m.options.sigma_px = m.detector->nominal_sigma_px();
  }
  m.estimator =
      std::make_unique<MvrpEstimator>(scene.intrinsics, scene.pitch_deg, scene.beacons, m.options);
  return c;
}

std::unique_ptr<DetectorChain> DetectorChain::CreateExternal(const Scene& scene,
                                                             const std::string& name,
                                                             const Pose& prior) {
  std::string err;
  auto c = Create(scene, kOracle, prior, &err);  // the oracles have no detector
  c->name_ = name;
  Impl& m = *c->impl_;
  m.external = true;
  // The nominal pixel noise: the scene's detectors.NAME.sigma_px, else the registry's default by
  // name (a built-in detector's, or 1 px for a name the registry does not know).
  const ParamMap params = DetectorParamsFor(scene, name);
  const auto it = params.find("sigma_px");
  m.options.sigma_px = it != params.end() ? it->second : DefaultSigmaPx(name);
  m.estimator =
      std::make_unique<MvrpEstimator>(scene.intrinsics, scene.pitch_deg, scene.beacons, m.options);
  return c;
}

const DetectorChain::Frame& DetectorChain::StepPoints(const std::vector<Eigen::Vector2d>& points,
                                                      const std::vector<BeaconTruth>& truth,
                                                      double t_fe_ms) {
  impl_->given = &points;
  Step(cv::Mat(), truth);
  impl_->given = nullptr;
  frame_.t_fe_ms = t_fe_ms;
  return frame_;
}

const DetectorChain::Frame& DetectorChain::Step(const cv::Mat& v,
                                                const std::vector<BeaconTruth>& truth) {
  Impl& m = *impl_;
  Frame& f = frame_;
  f.extracted.clear();
  f.t_fe_ms = 0;
  if (m.external) {
    if (m.given) f.extracted = *m.given;
  } else if (m.detector) {
    const auto t0 = Clock::now();
    m.detector->Detect(v, &m.points);
    f.t_fe_ms = Ms(Clock::now() - t0);
    for (const auto& p : m.points) f.extracted.emplace_back(p.pt.x, p.pt.y);
  } else {
    for (const auto& t : truth)
      if (t.visible)
        f.extracted.push_back(
            name_ == kOracle ? t.uv : Eigen::Vector2d(std::round(t.uv.x()), std::round(t.uv.y())));
  }
  // N_miss: visible beacons with no extracted point within T1 of their truth projection.
  f.n_visible = 0;
  f.n_miss = 0;
  for (const auto& t : truth) {
    if (!t.visible) continue;
    ++f.n_visible;
    bool found = false;
    for (const auto& e : f.extracted)
      if ((e - t.uv).norm() <= m.options.t1_px) {
        found = true;
        break;
      }
    f.n_miss += !found;
  }
  f.initial = m.next_initial;
  f.mvrp = m.estimator->Estimate(f.extracted, f.initial, m.frames_since_trusted);
  f.pnp = SolvePnpEstimate(m.scene->intrinsics, m.scene->pitch_deg, m.scene->beacons, f.extracted,
                           f.mvrp.pairs, f.initial, m.options, m.frames_since_trusted);
  if (UsableAsInitialValue(f.mvrp.status)) {
    m.next_initial = f.mvrp.pose;
    m.frames_since_trusted = 1;
  } else {
    ++m.frames_since_trusted;  // the initial value is carried forward; the truth moves on
  }
  return f;
}

std::vector<std::string> AllDetectorNames() {
  std::vector<std::string> names = DetectorNames();
  // The paper's three first, in the paper's order, then the rest as registered.
  std::vector<std::string> out = {"harris", "susan", "fast"};
  for (const auto& n : names)
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  out.push_back(kOracle);
  out.push_back(kOracleInt);
  return out;
}

std::string ParseDetectorList(const std::string& text, std::vector<std::string>* names) {
  names->clear();
  if (text == "all") {
    *names = AllDetectorNames();
    return "";
  }
  const auto known = AllDetectorNames();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    if (std::find(known.begin(), known.end(), item) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      return "--detectors: unknown detector '" + item + "' (known: " + list + ", or all)";
    }
    if (std::find(names->begin(), names->end(), item) == names->end()) names->push_back(item);
  }
  if (names->empty()) return "--detectors: expected a comma-separated list of detectors or all";
  return "";
}

std::string ParseFrameRange(const std::string& text, int n, std::vector<int>* frames) {
  frames->clear();
  auto bad = [&](const std::string& why) {
    return "--frames " + text + ": " + why + " (expected START:END[:STEP] or i,j,k within 0.." +
           std::to_string(n - 1) + ")";
  };
  auto number = [](const std::string& s, int* v) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 9)
      return false;
    *v = std::stoi(s);
    return true;
  };
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(text);
    std::string p;
    while (std::getline(ss, p, ':')) parts.push_back(p);
    int a = 0, b = 0, step = 1;
    if (parts.size() < 2 || parts.size() > 3 || !number(parts[0], &a) || !number(parts[1], &b) ||
        (parts.size() == 3 && (!number(parts[2], &step) || step == 0)))
      return bad("not a range");
    if (a > b || b >= n) return bad("out of range");
    for (int f = a; f <= b; f += step) frames->push_back(f);
    return "";
  }
  if (text.empty() || text.back() == ',') return bad("empty");
  std::stringstream ss(text);
  std::string p;
  while (std::getline(ss, p, ',')) {
    int f = 0;
    if (!number(p, &f)) return bad("not a frame number: '" + p + "'");
    if (f >= n) return bad("out of range");
    if (!frames->empty() && f <= frames->back()) return bad("frames must increase");
    frames->push_back(f);
  }
  if (frames->empty()) return bad("empty");
  return "";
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
  for (const Match& m : in.excluded)
    r->excluded += (r->excluded.empty() ? "" : ";") + std::to_string(m.beacon);
  const Eigen::Matrix<double, 6, 1> err = PoseDifference(r->estimate, r->truth);
  r->pos_error_m = err.head<3>().norm();
  r->att_error_deg = err.tail<3>().norm();
  r->nees = 0;
  if (in.has_covariance) r->nees = err.dot(in.cov.ldlt().solve(err));
  const bool ok = e.status == FrameStatus::kOk;
  r->hmi =
      ok && in.has_covariance && (r->pos_error_m > in.pl_pos_m || r->att_error_deg > in.pl_att_deg);
  r->misleading = ok && (r->pos_error_m > o.alert_limit_m || r->att_error_deg > o.alert_limit_deg);
}

// The rows (mvrp, then solvepnp) of one chain's frame.
void AppendRows(const FrameInput& in, const DetectorChain& chain, const DetectorChain::Frame& cf,
                const MvrpOptions& base_options, std::vector<FrameRow>* out) {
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
    r.frame = in.frame;
    r.detector = chain.name();
    r.estimator = e == &cf.mvrp ? "mvrp" : "solvepnp";
    r.truth = in.truth_pose;
    r.estimate = e->pose;
    r.n_visible = cf.n_visible;
    r.n_extracted = static_cast<int>(cf.extracted.size());
    r.n_miss = cf.n_miss;
    r.n_matched = static_cast<int>(e->pairs.size());
    r.n_rejected = static_cast<int>(cf.mvrp.rejected.size());
    r.reproj_rms_px = e->reproj_rms_px;
    r.iterations = e->iterations;
    r.status = ToString(e->status);
    r.t_fe_ms = cf.t_fe_ms;
    r.t_match_ms = cf.mvrp.t_match_ms;
    r.t_lm_ms = e->t_lm_ms;
    r.pixel_err_sq_sum = err_sq;
    r.pixel_err_count = err_n;
    r.crb_unit_sigma = in.crb;
    ScoreIntegrity(*e, options, &r);
    out->push_back(std::move(r));
  }
}

// Frames are rendered in blocks; while the chains work through one block (on `jobs` threads, each
// chain through the block's frames in order, so every chain sees exactly the sequence it would
// alone), the next block is rendered. Rows are assembled in frame, detector, estimator order.
constexpr size_t kBlockFrames = 8;

}  // namespace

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

void AppendFrameRows(const FrameInput& in, const DetectorChain& chain,
                     const DetectorChain::Frame& cf, const MvrpOptions& options,
                     std::vector<FrameRow>* out) {
  AppendRows(in, chain, cf, options, out);
}

int DefaultJobs() { return std::max(1u, std::thread::hardware_concurrency()); }

std::string RunSweep(const Scene& scene, const SweepConfig& config, SweepResult* result) {
  const int n_frames = static_cast<int>(scene.trajectory.size());
  std::vector<int> frames = config.frames;
  if (frames.empty())
    for (int f = 0; f < n_frames; ++f) frames.push_back(f);
  if (config.jobs < 1) return "--jobs: expected at least 1";

  const Pose prior = PriorPose(scene, scene.trajectory[frames.front()]);
  const MvrpOptions base_options = EstimatorOptions(scene);
  std::string err;
  std::vector<std::unique_ptr<DetectorChain>> chains;
  for (const auto& name : config.detectors) {
    chains.push_back(DetectorChain::Create(scene, name, prior, &err));
    if (!chains.back()) return err;
  }
  auto renderer = SceneRenderer::Create(scene, &err);
  if (!renderer) return err;
  result->context = renderer->ContextDescription();
  result->rows.clear();
  result->truth_csv = TruthCsvHeader("visible");

  RenderedFrame frame;
  // Renders frames[begin, end) into *block (buffers reused). False when interrupted.
  auto render_block = [&](size_t begin, size_t end, std::vector<FrameInput>* block) {
    block->resize(end - begin);
    for (size_t i = begin; i < end; ++i) {
      if (Interrupted()) return false;
      FrameInput& in = (*block)[i - begin];
      in.frame = frames[i];
      in.truth_pose = scene.trajectory[in.frame];
      renderer->Render(in.frame, in.truth_pose, &frame);
      in.truth = FrameTruth(scene, in.truth_pose, &frame.beacon_visible);
      VChannel(frame.rgb, &in.v);
      in.crb = CrbUnitSigma(scene, in.truth_pose, in.truth);
    }
    return true;
  };
  // Runs every chain through the block; rows[c] gets chain c's rows.
  std::vector<std::vector<FrameRow>> rows(chains.size());
  auto run_chain = [&](size_t c, const std::vector<FrameInput>& block) {
    rows[c].clear();
    for (const FrameInput& in : block)
      AppendRows(in, *chains[c], chains[c]->Step(in.v, in.truth), base_options, &rows[c]);
  };
  auto run_block = [&](const std::vector<FrameInput>& block) {
    const size_t workers = std::min<size_t>(config.jobs, chains.size());
    if (workers <= 1) {
      for (size_t c = 0; c < chains.size(); ++c) run_chain(c, block);
      return;
    }
    std::atomic<size_t> next{0};
    std::vector<std::thread> threads;
    for (size_t w = 0; w < workers; ++w)
      threads.emplace_back([&] {
        for (size_t c; (c = next++) < chains.size();) run_chain(c, block);
      });
    for (auto& t : threads) t.join();
  };
  auto collect = [&](const std::vector<FrameInput>& block) {
    for (size_t i = 0; i < block.size(); ++i) {
      result->truth_csv += TruthCsvRows(block[i].frame, block[i].truth, true);
      for (size_t c = 0; c < chains.size(); ++c)
        for (int e = 0; e < 2; ++e) result->rows.push_back(std::move(rows[c][2 * i + e]));
    }
  };

  std::vector<FrameInput> current, next;
  if (!render_block(0, std::min(kBlockFrames, frames.size()), &current))
    return "interrupted (nothing written)";
  for (size_t begin = 0; begin < frames.size(); begin += kBlockFrames) {
    const size_t next_begin = begin + kBlockFrames;
    const size_t next_end = std::min(next_begin + kBlockFrames, frames.size());
    bool rendered = true;
    if (config.jobs > 1) {
      // The chains on their threads, the next block's rendering here (the GL context's thread).
      std::thread work([&] { run_block(current); });
      if (next_begin < frames.size()) rendered = render_block(next_begin, next_end, &next);
      work.join();
    } else {
      run_block(current);
      if (next_begin < frames.size()) rendered = render_block(next_begin, next_end, &next);
    }
    collect(current);
    if (config.progress)
      config.progress(static_cast<int>(std::min(next_begin, frames.size())),
                      static_cast<int>(frames.size()));
    if (!rendered || Interrupted()) return "interrupted (nothing written)";
    std::swap(current, next);
  }
  return "";
}

namespace {

std::string Fmt(const char* fmt, double v) { return Format(fmt, v); }

Eigen::Matrix<double, 6, 1> AbsError(const FrameRow& r) {
  return PoseDifference(r.estimate, r.truth).cwiseAbs();
}

}  // namespace

std::string FramesCsv(const std::vector<FrameRow>& rows) {
  std::string out =
      "frame,detector,estimator,x,y,z,psi,theta,phi,x_est,y_est,z_est,psi_est,theta_est,phi_est,"
      "n_visible,n_extracted,n_miss,n_matched,n_rejected,reproj_rms_px,iterations,status,sigma_px,"
      "sigma_x,sigma_y,sigma_z,sigma_psi,sigma_theta,sigma_phi,chi2,chi2_dof,chi2_threshold,"
      "pl_pos_m,pl_att_deg,excluded,pos_error_m,att_error_deg,nees,hmi,misleading,t_fe_ms,"
      "t_match_ms,t_lm_ms\n";
  // Rounded to the printed precision (+ 0.0 turns -0 into 0) so that "-0.000000" never appears.
  auto clean = [](Eigen::Matrix<double, 6, 1> v, double scale) {
    for (int i = 0; i < 6; ++i) v[i] = std::round(v[i] * scale) / scale + 0.0;
    return v;
  };
  for (const auto& r : rows) {
    const auto t = clean(r.truth.Vector(), 1e4), e = clean(r.estimate.Vector(), 1e6);
    AppendFormat(
        &out,
        "%d,%s,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,%d,%d,%d,%d,"
        "%.4f,%d,%s,",
        r.frame, r.detector.c_str(), r.estimator.c_str(), t[0], t[1], t[2], t[3], t[4], t[5], e[0],
        e[1], e[2], e[3], e[4], e[5], r.n_visible, r.n_extracted, r.n_miss, r.n_matched,
        r.n_rejected, r.reproj_rms_px, r.iterations, r.status.c_str());
    // Integrity; the covariance's cells are empty without one.
    const auto sd = clean(r.sigma, 1e6);
    AppendFormat(&out, "%.4f,", r.sigma_px);
    if (r.has_covariance)
      AppendFormat(&out, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,", sd[0], sd[1], sd[2], sd[3], sd[4],
                   sd[5]);
    else
      out += ",,,,,,";
    AppendFormat(&out, "%.4f,%d,%.4f,", r.chi2, r.chi2_dof, r.chi2_threshold);
    if (r.has_covariance)
      AppendFormat(&out, "%.6f,%.6f,", r.pl_pos_m, r.pl_att_deg);
    else
      out += ",,";
    out += r.excluded;
    AppendFormat(&out, ",%.6f,%.6f,", r.pos_error_m + 0.0, r.att_error_deg + 0.0);
    if (r.has_covariance) AppendFormat(&out, "%.4f", r.nees);
    // Timings last (measurements, not results).
    AppendFormat(&out, ",%d,%d,%.4f,%.4f,%.4f\n", r.hmi ? 1 : 0, r.misleading ? 1 : 0, r.t_fe_ms,
                 r.t_match_ms, r.t_lm_ms);
  }
  return out;
}

std::vector<SummaryRow> Summarize(const std::vector<FrameRow>& rows) {
  std::vector<SummaryRow> out;
  std::map<std::pair<std::string, std::string>, size_t> index;
  std::vector<double> err_sq, err_n;
  std::vector<int> pl_n;  // rows with a covariance
  for (const auto& r : rows) {
    const auto key = std::make_pair(r.detector, r.estimator);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, out.size()).first;
      out.push_back(SummaryRow{r.detector, r.estimator});
      err_sq.push_back(0);
      err_n.push_back(0);
      pl_n.push_back(0);
    }
    SummaryRow& s = out[it->second];
    ++s.frames;
    s.t_fe_ms += r.t_fe_ms;
    s.t_match_ms += r.t_match_ms;
    s.t_lm_ms += r.t_lm_ms;
    s.n_miss += r.n_miss;
    s.mean_abs_error += AbsError(r);
    s.share_ok += r.status == "ok";
    s.share_lost += r.status == "lost";
    s.share_diverged += r.status == "diverged";
    s.share_unchecked += r.status == "unchecked";
    s.share_inconsistent += r.status == "inconsistent";
    s.share_unavailable += r.status == "unavailable";
    s.ok += r.status == "ok";
    s.hmi += r.hmi;
    s.misleading += r.misleading;
    s.excluded += !r.excluded.empty();
    if (r.status == "ok" && r.has_covariance) s.mean_nees_ok += r.nees;
    if (r.has_covariance) {
      s.mean_pl_pos_m += r.pl_pos_m;
      s.mean_pl_att_deg += r.pl_att_deg;
      ++pl_n[it->second];
    }
    s.sigma_px = r.sigma_px;
    err_sq[it->second] += r.pixel_err_sq_sum;
    err_n[it->second] += r.pixel_err_count;
  }
  for (size_t i = 0; i < out.size(); ++i) {
    SummaryRow& s = out[i];
    const double n = std::max(1, s.frames);
    s.t_fe_ms /= n;
    s.t_match_ms /= n;
    s.t_lm_ms /= n;
    s.n_miss /= n;
    s.mean_abs_error /= n;
    s.share_ok /= n;
    s.share_lost /= n;
    s.share_diverged /= n;
    s.share_unchecked /= n;
    s.share_inconsistent /= n;
    s.share_unavailable /= n;
    s.hmi_share = s.ok > 0 ? static_cast<double>(s.hmi) / s.ok : 0.0;
    s.misleading_share = s.ok > 0 ? static_cast<double>(s.misleading) / s.ok : 0.0;
    s.mean_nees_ok /= std::max(1, s.ok);
    s.mean_pl_pos_m /= std::max(1, pl_n[i]);
    s.mean_pl_att_deg /= std::max(1, pl_n[i]);
    // 2-D distances: E[d^2] = 2 sigma^2 for an isotropic per-axis sigma.
    s.pixel_sigma = err_n[i] > 0 ? std::sqrt(err_sq[i] / (2.0 * err_n[i])) : 0.0;
  }
  // Cramér–Rao: mean over frames of E|e_i| = sqrt(2/pi) * sigma_px * crb_i(1 px).
  for (const auto& r : rows) {
    SummaryRow& s = out[index[{r.detector, r.estimator}]];
    s.crb_mean_abs +=
        std::sqrt(2.0 / kPi) * s.pixel_sigma * r.crb_unit_sigma / std::max(1, s.frames);
  }
  return out;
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

}  // namespace

std::string SummaryCsv(const Scene& scene, const std::vector<FrameRow>& rows) {
  std::string out =
      "detector,estimator,frames,t_fe_ms,t_match_ms,t_lm_ms,n_miss,e_x,e_y,e_z,e_psi,e_theta,e_phi,"
      "share_ok,share_lost,share_diverged,pixel_sigma,crb_x,crb_y,crb_z,crb_psi,crb_theta,crb_"
      "phi,share_unchecked,share_inconsistent,share_unavailable,sigma_px,ok,hmi,hmi_share,"
      "misleading,misleading_share,mean_pl_pos_m,mean_pl_att_deg,mean_nees_ok,excluded_frames\n";
  for (const auto& s : Summarize(rows)) {
    const auto& e = s.mean_abs_error;
    const auto& c = s.crb_mean_abs;
    AppendFormat(
        &out,
        "%s,%s,%d,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.5f,"
        "%.5f,%.5f,%.5f,%.5f,%.5f\n",
        s.detector.c_str(), s.estimator.c_str(), s.frames, s.t_fe_ms, s.t_match_ms, s.t_lm_ms,
        s.n_miss, e[0], e[1], e[2], e[3], e[4], e[5], s.share_ok, s.share_lost, s.share_diverged,
        s.pixel_sigma, c[0], c[1], c[2], c[3], c[4], c[5]);
    out.back() = ',';
    AppendFormat(&out, "%.4f,%.4f,%.4f,%.4f,%d,%d,%.5f,%d,%.5f,%.5f,%.5f,%.4f,%d\n",
                 s.share_unchecked, s.share_inconsistent, s.share_unavailable, s.sigma_px, s.ok,
                 s.hmi, s.hmi_share, s.misleading, s.misleading_share, s.mean_pl_pos_m,
                 s.mean_pl_att_deg, s.mean_nees_ok, s.excluded);
  }
  if (IsPaperScene(scene))
    for (const auto& p : kPaperRows) {
      AppendFormat(&out,
                   "%s,paper,71,%.4f,,,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,,,,,,,,,,,,,,,,,,,,,,,\n",
                   p.detector, p.t_fe_ms, p.n_miss, p.e[0], p.e[1], p.e[2], p.e[3], p.e[4], p.e[5]);
    }
  return out;
}

std::string SummaryMarkdown(const Scene& scene, const std::vector<FrameRow>& rows) {
  const auto summary = Summarize(rows);
  const bool paper = IsPaperScene(scene);
  std::ostringstream md;
  int frames = 0;
  if (!summary.empty()) frames = summary.front().frames;
  md << "# Sweep of " << scene.name << " (" << frames << " frames)\n\n";
  md << "## Table 2: time of feature extraction\n\n| detector | t_FE (ms) | t_match (ms) | t_LM "
        "mvrp (ms) |\n|---|---|---|---|\n";
  for (const auto& s : summary)
    if (s.estimator == "mvrp")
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
    md << "| " << s.detector << " | " << s.estimator << " | " << Fmt("%.2f", s.n_miss);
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
    md << "| " << s.detector << " | " << s.estimator << " | " << Fmt("%.2f", s.sigma_px);
    for (double share : {s.share_ok, s.share_unchecked, s.share_inconsistent, s.share_unavailable,
                         s.share_lost, s.share_diverged})
      md << " | " << Fmt("%.0f%%", 100 * share);
    md << " | " << s.hmi << " (" << Fmt("%.2f%%", 100 * s.hmi_share) << ") | " << s.misleading
       << " (" << Fmt("%.1f%%", 100 * s.misleading_share) << ") | " << Fmt("%.3f", s.mean_pl_pos_m)
       << " | " << Fmt("%.3f", s.mean_pl_att_deg) << " | " << Fmt("%.1f", s.mean_nees_ok) << " | "
       << s.excluded << " |\n";
  }
  md << "\n## Cramér–Rao bound at each detector's measured pixel error\n\n"
        "Mean over frames of sqrt(2/pi)·sigma_i, the expected |e| of an efficient estimator, where "
        "sigma_i comes from (JᵀJ)⁻¹σ² at the truth with the visible beacons and σ is the "
        "detector's "
        "per-axis pixel error (RMS of its inlier matched points against the truth projections).\n\n"
        "| detector | σ (px) | x (m) | y (m) | z (m) | psi (°) | theta (°) | phi (°) "
        "|\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : summary) {
    if (s.estimator != "mvrp") continue;
    md << "| " << s.detector << " | " << Fmt("%.3f", s.pixel_sigma);
    for (int i = 0; i < 6; ++i) md << " | " << Fmt("%.4f", s.crb_mean_abs[i]);
    md << " |\n";
  }
  return md.str();
}

std::string TumTrajectory(const std::vector<FrameRow>& rows, const std::string& detector,
                          const std::string& estimator) {
  std::string out = "# t tx ty tz qx qy qz qw  (tanker in the UAV frame; t = frame index)\n";
  int last_frame = -1;
  for (const auto& r : rows) {
    const bool truth = detector.empty();
    if (truth ? r.frame == last_frame : (r.detector != detector || r.estimator != estimator))
      continue;
    last_frame = r.frame;
    const Pose& p = truth ? r.truth : r.estimate;
    const Eigen::Quaterniond q(Eigen::Matrix3d(UavFromTanker(p).block<3, 3>(0, 0)));
    AppendFormat(&out, "%d %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", r.frame, p.x, p.y, p.z, q.x(),
                 q.y(), q.z(), q.w());
  }
  return out;
}

}  // namespace mvrp
