#include "vision/beacon_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

#include "vision/params.h"

namespace mvrp {

std::string BeaconFitOptions::Check() const { return CheckFields(*this); }

namespace {

constexpr int kMaxSide = 2 * 12 + 1;
constexpr double kSqrt2 = 1.4142135623730951;
constexpr double kInvSqrtPi = 0.5641895835477563;
constexpr double kInvSqrt2Pi = 0.3989422804014327;
constexpr double kLightPixelDn = 5;        // a pixel belongs to the light where A·L >= this
constexpr double kCentreTolerance = 5e-3;  // px: converged when the centre moves less than this

// Parameter indices: the light, then the background (the step's four only with a step).
enum { kU0, kV0, kA, kR, kS, kB0, kBu, kBv, kH, kPhi, kC, kW };

// The window: pixel values relative to its centre pixel (cx, cy), raster order.
struct Window {
  int cx = 0, cy = 0, r = 0, side = 0;
  std::array<float, kMaxSide * kMaxSide> value;
  float at(int x, int y) const { return value[(y + r) * side + (x + r)]; }
};

bool Extract(const cv::Mat& v, int cx, int cy, int r, Window* w) {
  if (cx - r < 0 || cy - r < 0 || cx + r >= v.cols || cy + r >= v.rows) return false;
  w->cx = cx, w->cy = cy, w->r = r, w->side = 2 * r + 1;
  for (int y = -r; y <= r; ++y) {
    const uchar* row = v.ptr<uchar>(cy + y);
    for (int x = -r; x <= r; ++x) w->value[(y + r) * w->side + (x + r)] = row[cx + x];
  }
  return true;
}

// What the data say before the fit: perimeter levels, the peak, the light's bright pixels and the
// dominant edge of the background.
struct Start {
  bool light = false;  // the peak exceeds the perimeter's 90th percentile by min_contrast
  double hi = 0, median = 0, peak = 0;
  double u0 = 0, v0 = 0, disc_radius = 1;  // centroid and size of the bright pixels
  bool step = false;
  double phi = 0, c = 0;  // the step's normal angle (toward the bright side) and offset
  double step_base = 0, step_height = 0;
};

Start Analyse(const Window& w, const BeaconFitOptions& o) {
  Start s;
  const int r = w.r, n = 8 * r;
  std::array<float, 8 * 12> levels;
  int k = 0;
  for (int i = -r; i < r; ++i) {
    levels[k++] = w.at(i, -r), levels[k++] = w.at(r, i);
    levels[k++] = w.at(-i, r), levels[k++] = w.at(-r, -i);
  }
  auto at = [&](int i) {
    std::nth_element(levels.begin(), levels.begin() + i, levels.begin() + n);
    return levels[i];
  };
  s.hi = at((9 * n) / 10);
  s.peak = *std::max_element(w.value.begin(), w.value.begin() + w.side * w.side);
  s.light = s.peak - s.hi >= o.min_contrast;
  // Not a light, unless a saturated spot reaches the perimeter (a detection on the rim of a
  // large light): then only its centroid, for the caller to re-centre the window.
  if (!s.light && s.peak < o.saturation) return s;
  // The light: pixels brighter than halfway from the bright background to the peak.
  const double level = s.light ? 0.5 * (s.peak + s.hi) : o.saturation;
  double sx = 0, sy = 0;
  int count = 0;
  for (int y = -r; y <= r; ++y)
    for (int x = -r; x <= r; ++x)
      if (w.at(x, y) >= level) ++count, sx += x, sy += y;
  if (count) s.u0 = sx / count, s.v0 = sy / count;
  s.disc_radius = std::max(0.5, std::sqrt(count / CV_PI));
  if (!s.light) return s;
  s.median = at(n / 2);
  // The step: of 8 orientations, the one along which the pixels away from the light split best
  // into a dark and a bright side (1-px bins of the distance along the normal; the split that
  // explains the most variance), and the place of that split.
  const double keep_out2 = (s.disc_radius + 1.5) * (s.disc_radius + 1.5);
  std::array<cv::Point3f, kMaxSide * kMaxSide> background;  // x, y, value
  int nb = 0;
  double total = 0;
  for (int y = -r; y <= r; ++y)
    for (int x = -r; x <= r; ++x) {
      const float value = w.at(x, y);
      if (value >= level || (x - s.u0) * (x - s.u0) + (y - s.v0) * (y - s.v0) < keep_out2) continue;
      background[nb++] = cv::Point3f(static_cast<float>(x), static_cast<float>(y), value);
      total += value;
    }
  constexpr int kAngles = 8, kMaxBins = 40;
  const double offset = kSqrt2 * r + 0.5;
  const int bins = static_cast<int>(2 * offset) + 1;
  double best = 0;
  for (int a = 0; a < kAngles; ++a) {
    const double phi = CV_PI * a / kAngles, nx = std::cos(phi), ny = std::sin(phi);
    std::array<double, kMaxBins> sum{};
    std::array<int, kMaxBins> num{};
    for (int i = 0; i < nb; ++i) {
      const int b = static_cast<int>(nx * background[i].x + ny * background[i].y + offset);
      sum[b] += background[i].z, ++num[b];
    }
    double left = 0;
    int nleft = 0;
    for (int b = 0; b + 1 < bins; ++b) {
      left += sum[b], nleft += num[b];
      const int nright = nb - nleft;
      if (nleft < 3 || nright < 3) continue;
      const double mean_left = left / nleft, mean_right = (total - left) / nright;
      const double diff = mean_right - mean_left;
      const double explained = static_cast<double>(nleft) * nright / nb * diff * diff;
      if (explained <= best || std::abs(diff) < o.min_step) continue;
      best = explained;
      const double split = b + 1 - offset;  // along (nx, ny), between bins b and b + 1
      s.step = true;
      s.step_height = std::abs(diff);
      s.step_base = std::min(mean_left, mean_right);
      s.phi = diff > 0 ? phi : phi + CV_PI;
      s.c = diff > 0 ? split : -split;
    }
  }
  return s;
}

// erfc(x) with its derivative's exp(−x²) (Abramowitz and Stegun 7.1.26, |error| < 1.5e-7).
inline double Erfc(double x, double* exp_mx2) {
  const double e = std::exp(-x * x);
  *exp_mx2 = e;
  const double ax = std::abs(x), t = 1 / (1 + 0.3275911 * ax);
  const double y = t *
                   (0.254829592 +
                    t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429)))) *
                   e;
  return x >= 0 ? y : 2 - y;
}

template <int NP>
using Vec = Eigen::Matrix<double, NP, 1>;

// H = JᵀJ and g = Jᵀr of the rows √w·j and √w·r (and Σ w r², the row count when asked for).
template <int NP>
void Assemble(const double* jbuf, const double* rbuf, int rows, Eigen::Matrix<double, NP, NP>* H,
              Vec<NP>* g, double* weighted_rss, int* residuals) {
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, NP, Eigen::RowMajor>> Jr(jbuf, rows,
                                                                                        NP);
  const Eigen::Map<const Eigen::VectorXd> r(rbuf, rows);
  H->setZero();
  H->template selfadjointView<Eigen::Lower>().rankUpdate(Jr.transpose());
  *H = H->template selfadjointView<Eigen::Lower>();
  *g = Jr.transpose() * r;
  if (weighted_rss) *weighted_rss = r.squaredNorm();
  if (residuals) *residuals = rows;
}

// Robust cost of the residuals and, when H is not null, the weighted normal equations H = Σ w·j·jᵀ
// and g = Σ w·r·j, w = 1 / (1 + r²/σ²) (Cauchy's loss, iteratively reweighted).
template <int NP>
double Evaluate(const Window& w, const Vec<NP>& p, const BeaconFitOptions& o,
                Eigen::Matrix<double, NP, NP>* H, Vec<NP>* g, double* weighted_rss = nullptr,
                int* residuals = nullptr) {
  const double u0 = p[kU0], v0 = p[kV0], A = p[kA], R = p[kR], s = p[kS];
  const double inv_s = 1 / (kSqrt2 * s);
  double cphi = 1, sphi = 0, iw = 1, h = 0, c = 0;
  if constexpr (NP == 12)
    cphi = std::cos(p[kPhi]), sphi = std::sin(p[kPhi]), iw = 1 / p[kW], h = p[kH], c = p[kC];
  const double inv_sigma2 = 1 / (o.robust_scale * o.robust_scale);
  // Rows √w·j and √w·r of the weighted least-squares problem, then H = JᵀJ, g = Jᵀr.
  // The robust cost Σ log(1 + q) as the log of products of (1 + q), 16 pixels at a time (q <= 65025
  // / robust_scale², so a product stays finite), one log per 16 pixels.
  alignas(32) std::array<double, kMaxSide * kMaxSide * NP> jbuf;
  alignas(32) std::array<double, kMaxSide * kMaxSide> rbuf;
  int rows = 0, in_product = 0;
  double cost = 0, product = 1;
  for (int y = -w.r; y <= w.r; ++y)
    for (int x = -w.r; x <= w.r; ++x) {
      const double value = w.at(x, y);
      // The light.
      const double dx = x - u0, dy = y - v0, d = std::sqrt(dx * dx + dy * dy);
      const double t = (d - R) * inv_s;
      double L = 0, dL_dt = 0;
      if (t < 3.5) {  // A·erfc(3.5) < 0.01 DN for A < 1e4
        double e;
        L = 0.5 * Erfc(t, &e);
        dL_dt = -kInvSqrtPi * e;
      }
      // The background.
      double model = p[kB0] + p[kBu] * x + p[kBv] * y + A * L;
      double Phi = 0, phi_z = 0, z = 0;
      if constexpr (NP == 12) {
        z = (cphi * x + sphi * y - c) * iw;
        if (std::abs(z) < 4.5) {  // h·Φ(−4.5) < 0.001 DN
          double e;
          Phi = 0.5 * Erfc(-z / kSqrt2, &e);
          phi_z = kInvSqrt2Pi * e;
        } else {
          Phi = z > 0;
        }
        model += h * Phi;
      }
      const bool censored = value >= o.saturation;
      if (censored && model >= o.saturation) continue;  // residual 0, no gradient
      const double res = censored ? model - o.saturation : model - value;
      const double q = res * res * inv_sigma2;
      product *= 1 + q;
      if (++in_product == 16) cost += std::log(product), product = 1, in_product = 0;
      if (!H) continue;
      const double sqrt_weight = 1 / std::sqrt(1 + q);
      const double dL_dd = dL_dt * inv_s, inv_d = d > 1e-12 ? 1 / d : 0;
      double* j = &jbuf[rows * NP];
      rbuf[rows++] = sqrt_weight * res;
      const double light = -sqrt_weight * A * dL_dd;
      j[kU0] = light * dx * inv_d;
      j[kV0] = light * dy * inv_d;
      j[kA] = sqrt_weight * L;
      j[kR] = light;
      j[kS] = -sqrt_weight * A * dL_dt * t / s;
      j[kB0] = sqrt_weight, j[kBu] = sqrt_weight * x, j[kBv] = sqrt_weight * y;
      if constexpr (NP == 12) {
        const double edge = sqrt_weight * h * phi_z * iw;
        j[kH] = sqrt_weight * Phi;
        j[kPhi] = edge * (-sphi * x + cphi * y);
        j[kC] = -edge;
        j[kW] = -edge * z;
      }
    }
  cost += std::log(product);
  if (H) Assemble<NP>(jbuf.data(), rbuf.data(), rows, H, g, weighted_rss, residuals);
  return 0.5 * o.robust_scale * o.robust_scale * cost;
}

// Keeps the parameters where the model means something.
template <int NP>
void Clamp(int r, Vec<NP>* p) {
  (*p)[kR] = std::clamp((*p)[kR], 0.0, static_cast<double>(r));
  (*p)[kS] = std::clamp((*p)[kS], 0.25, 0.5 * r);
  (*p)[kU0] = std::clamp((*p)[kU0], -1.0 * r, 1.0 * r);
  (*p)[kV0] = std::clamp((*p)[kV0], -1.0 * r, 1.0 * r);
  if constexpr (NP == 12) (*p)[kW] = std::clamp((*p)[kW], 0.2, static_cast<double>(r));
}

template <int NP>
bool Solve(const Window& w, const BeaconFitOptions& o, Vec<NP>* p, int* iterations) {
  // Levenberg–Marquardt with Marquardt's scaling and Nielsen's damping update.
  Eigen::Matrix<double, NP, NP> H, Hd, H2;
  Vec<NP> g, g2, trial;
  double cost = Evaluate<NP>(w, *p, o, &H, &g), lambda = 0.1, nu = 2;
  int it = 0, evaluations = 1;
  while (it < o.max_iterations && evaluations < 3 * o.max_iterations) {
    Hd = H;
    Hd.diagonal() += lambda * (H.diagonal().array() + 1e-9).matrix();
    Vec<NP> delta = Hd.ldlt().solve(-g);
    if (!delta.allFinite()) return false;
    trial = *p + delta;
    Clamp<NP>(w.r, &trial);
    delta = trial - *p;
    const double predicted = -g.dot(delta) - 0.5 * delta.dot(H * delta);
    const double c2 = Evaluate<NP>(w, trial, o, &H2, &g2);
    ++evaluations;
    if (c2 < cost && predicted > 0) {
      const double rho = (cost - c2) / predicted;
      lambda *= std::max(1.0 / 3, 1 - std::pow(2 * rho - 1, 3));
      nu = 2;
      ++it;
      *p = trial, H = H2, g = g2, cost = c2;
      // Converged when the light's centre stops moving.
      if (std::hypot(delta[kU0], delta[kV0]) < kCentreTolerance) break;
    } else {
      lambda *= nu;
      nu *= 2;
      if (nu > 1e6) break;  // no descent left: at a minimum to working precision
    }
  }
  *iterations = it;
  return p->allFinite();
}

// RMS of the residuals over the light's pixels (A·L >= kLightPixelDn).
template <int NP>
double LightRms(const Window& w, const Vec<NP>& p, const BeaconFitOptions& o) {
  double sum = 0;
  int n = 0;
  const double inv_s = 1 / (kSqrt2 * p[kS]);
  for (int y = -w.r; y <= w.r; ++y)
    for (int x = -w.r; x <= w.r; ++x) {
      const double d = std::sqrt((x - p[kU0]) * (x - p[kU0]) + (y - p[kV0]) * (y - p[kV0]));
      double e;
      const double light = p[kA] * 0.5 * Erfc((d - p[kR]) * inv_s, &e);
      if (light < kLightPixelDn) continue;
      double model = p[kB0] + p[kBu] * x + p[kBv] * y + light;
      if constexpr (NP == 12)
        model +=
            p[kH] * 0.5 *
            Erfc(-(std::cos(p[kPhi]) * x + std::sin(p[kPhi]) * y - p[kC]) / (p[kW] * kSqrt2), &e);
      const double value = w.at(x, y);
      const double res =
          value >= o.saturation ? std::min(0.0, model - o.saturation) : model - value;
      sum += res * res, ++n;
    }
  return n ? std::sqrt(sum / n) : 1e9;
}

// The covariance of the light's centre (u0, v0) at the solution: the (u0, v0) block of H^-1, H
// the robust-weighted normal matrix, scaled by the larger of the weighted residual variance
// (sum w r² / (n - NP)) and the frame's noise variance. False when H is singular there.
template <int NP>
bool CentreCovariance(const Window& w, const Vec<NP>& p, const BeaconFitOptions& o, double noise_dn,
                      double cov[3], double* excess) {
  Eigen::Matrix<double, NP, NP> H;
  Vec<NP> g;
  double wrss = 0;
  int rows = 0;
  Evaluate<NP>(w, p, o, &H, &g, &wrss, &rows);
  if (rows <= NP) return false;
  const double s2 = std::max(wrss / (rows - NP), noise_dn * noise_dn);
  *excess = s2 > 0 ? 1.0 - noise_dn * noise_dn / s2 : 0.0;  // the share beyond the frame's noise
  // Parameters at a bound (R = 0, the blur's floor) leave H nearly singular along them: a tiny
  // ridge keeps the inverse finite without touching the well-determined centre.
  H.diagonal() += 1e-9 * (H.diagonal().array() + 1e-12).matrix();
  const Eigen::LDLT<Eigen::Matrix<double, NP, NP>> ldlt(H);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, NP, NP> inv = ldlt.solve(Eigen::Matrix<double, NP, NP>::Identity());
  cov[0] = s2 * inv(kU0, kU0), cov[1] = s2 * 0.5 * (inv(kU0, kV0) + inv(kV0, kU0));
  cov[2] = s2 * inv(kV0, kV0);
  return std::isfinite(cov[0]) && std::isfinite(cov[1]) && std::isfinite(cov[2]) && cov[0] > 0 &&
         cov[2] > 0 && cov[0] * cov[2] > cov[1] * cov[1];
}

template <int NP>
BeaconFitResult FitModel(const Window& w, const Start& s, const BeaconFitOptions& o,
                         double noise_dn) {
  Vec<NP> p = Vec<NP>::Zero();
  const double b = s.step ? s.step_base : s.median;
  p[kU0] = s.u0, p[kV0] = s.v0, p[kR] = s.disc_radius, p[kS] = 0.7;
  p[kA] = s.peak >= o.saturation ? 2 * (o.saturation - b) : 1.5 * (s.peak - b);
  p[kA] = std::max(p[kA], 1.0);
  p[kB0] = b;
  if constexpr (NP == 12) p[kH] = s.step_height, p[kPhi] = s.phi, p[kC] = s.c, p[kW] = 0.7;
  BeaconFitResult out;
  out.step = NP == 12;
  if (!Solve<NP>(w, o, &p, &out.iterations)) {
    out.status = BeaconFitStatus::kNotConverged;
    return out;
  }
  out.centre = cv::Point2d(w.cx + p[kU0], w.cy + p[kV0]);
  out.amplitude = p[kA], out.disc_radius = p[kR], out.psf_sigma = p[kS];
  out.rms = LightRms<NP>(w, p, o);
  out.status = BeaconFitStatus::kRefined;
  if (!(p[kA] > 0) || p[kR] >= w.r || std::abs(p[kU0]) >= w.r || std::abs(p[kV0]) >= w.r)
    out.status = BeaconFitStatus::kBadLight;
  else if (!(out.rms <= o.max_rms))
    out.status = BeaconFitStatus::kPoorFit;
  else if (!CentreCovariance<NP>(w, p, o, noise_dn, out.cov, &out.excess))
    out.status = BeaconFitStatus::kNotConverged;
  return out;
}

}  // namespace

BeaconFitResult FitBeacon(const cv::Mat& v, cv::Point2f start, const BeaconFitOptions& o,
                          double noise_dn) {
  CV_Assert(v.type() == CV_8UC1);
  BeaconFitResult out;
  out.centre = start;
  Window w;
  Start s;
  int cx = static_cast<int>(std::lround(start.x)), cy = static_cast<int>(std::lround(start.y));
  // At most twice: again centred on the light when the detection sits off it.
  for (int pass = 0; pass < 2; ++pass) {
    if (!Extract(v, cx, cy, o.radius, &w)) {
      out.status = BeaconFitStatus::kOutsideImage;
      return out;
    }
    s = Analyse(w, o);
    const bool off = std::abs(s.u0) > 1.5 || std::abs(s.v0) > 1.5;
    if (pass == 0 && off && (s.light || s.peak >= o.saturation)) {
      cx += static_cast<int>(std::lround(s.u0)), cy += static_cast<int>(std::lround(s.v0));
      continue;
    }
    if (!s.light) {
      out.status = BeaconFitStatus::kNoPeak;
      return out;
    }
    break;
  }
  // A light centroid already farther than max_shift (+1 px for what the fit may move) is not
  // this detection's light.
  if (std::hypot(cx + s.u0 - start.x, cy + s.v0 - start.y) > o.max_shift + 1) {
    out.status = BeaconFitStatus::kMovedTooFar;
    return out;
  }
  BeaconFitResult fit = s.step ? FitModel<12>(w, s, o, noise_dn) : FitModel<8>(w, s, o, noise_dn);
  if (fit.status == BeaconFitStatus::kRefined &&
      std::hypot(fit.centre.x - start.x, fit.centre.y - start.y) > o.max_shift)
    fit.status = BeaconFitStatus::kMovedTooFar;
  if (fit.status != BeaconFitStatus::kRefined) fit.centre = start;
  return fit;
}

void RefineBeaconFit(const cv::Mat& v, const BeaconFitOptions& options,
                     std::vector<FeaturePoint>* points, double noise_dn) {
  size_t kept = 0;
  for (size_t i = 0; i < points->size(); ++i) {
    FeaturePoint fp = (*points)[i];
    const BeaconFitResult fit = FitBeacon(v, fp.pt, options, noise_dn);
    if (fit.status == BeaconFitStatus::kRefined) {
      fp.pt = cv::Point2f(static_cast<float>(fit.centre.x), static_cast<float>(fit.centre.y));
      fp.fit_uu = static_cast<float>(fit.cov[0]);
      fp.fit_uv = static_cast<float>(fit.cov[1]);
      fp.fit_vv = static_cast<float>(fit.cov[2]);
      fp.fit_excess = static_cast<float>(fit.excess);
    } else if (options.drop_rejected)
      continue;
    (*points)[kept++] = fp;
  }
  points->resize(kept);
}

BeaconFitDetector::BeaconFitDetector(std::unique_ptr<Detector> base,
                                     const BeaconFitOptions& options)
    : base_(std::move(base)), options_(options), name_(base_->name() + "+fit") {}

void BeaconFitDetector::Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) {
  base_->Detect(v, out);
  Refine(v, out);
}

void BeaconFitDetector::Refine(const cv::Mat& v, std::vector<FeaturePoint>* points) {
  RefineBeaconFit(v, options_, points, frame_noise_dn());
}

DetectorParams BeaconFitDetector::Params() const {
  DetectorParams params = base_->Params();
  for (const auto& [key, value] : ToParams(options_, "fit_")) params[key] = value;
  return params;
}

}  // namespace mvrp
