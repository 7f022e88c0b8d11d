#include "estimator/acquisition.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <type_traits>
#include <utility>

#include "estimator/declared_options.h"
#include "estimator/integrity.h"
#include "estimator/lm_pose.h"
#include "util/options.h"

namespace mvrp {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

constexpr int kMaxAcquisitionBeacons = 64;
constexpr double kMaxPairTests = 1e8;  // max_candidates^2 x beacons^2 (CheckAcquisitionWork)
constexpr double kDedupePx = 1.5;      // a point this close to a better one is the same light
constexpr double kTau2 = 13.815510557964274;  // chi2inv_2(0.999)

// ---------------------------------------------------------------------------------------------
// Polynomials.

// The largest real root of m^3 + a m^2 + b m + c (Cardano / trigonometric), Newton-polished.
double LargestCubicRoot(double a, double b, double c) {
  const double Q = (a * a - 3 * b) / 9, R = (2 * a * a * a - 9 * a * b + 27 * c) / 54;
  double m;
  if (R * R < Q * Q * Q) {
    const double th = std::acos(std::clamp(R / std::sqrt(Q * Q * Q), -1.0, 1.0));
    m = -2 * std::sqrt(Q) * std::cos(th / 3) - a / 3;
    m = std::max(m, -2 * std::sqrt(Q) * std::cos((th + 2 * kPi) / 3) - a / 3);
    m = std::max(m, -2 * std::sqrt(Q) * std::cos((th - 2 * kPi) / 3) - a / 3);
  } else {
    const double A = -std::copysign(std::cbrt(std::abs(R) + std::sqrt(R * R - Q * Q * Q)), R);
    m = A + (A != 0 ? Q / A : 0) - a / 3;
  }
  for (int k = 0; k < 2; ++k) {
    const double f = ((m + a) * m + b) * m + c, df = (3 * m + 2 * a) * m + b;
    if (df != 0) m -= f / df;
  }
  return m;
}

// The real roots of c4 x^4 + c3 x^3 + c2 x^2 + c1 x + c0 (Ferrari through the resolvent cubic,
// each root polished by Newton's method on the quartic). Returns how many (at most 4).
int QuarticRoots(const double c[5], double roots[4]) {
  if (!(std::abs(c[4]) > 1e-14 * (std::abs(c[0]) + std::abs(c[1]) + std::abs(c[2]) +
                                  std::abs(c[3]) + std::abs(c[4]))))
    return 0;
  const double A = c[3] / c[4], B = c[2] / c[4], C = c[1] / c[4], D = c[0] / c[4];
  const double p = B - 3 * A * A / 8, q = C - A * B / 2 + A * A * A / 8,
               r = D - A * C / 4 + A * A * B / 16 - 3 * A * A * A * A / 256;
  double y[4];
  int n = 0;
  const auto quadratic = [&](double b, double cc) {
    double disc = b * b - 4 * cc;
    if (disc < 0 && disc > -1e-12 * (b * b + std::abs(cc) + 1e-300)) disc = 0;
    if (disc < 0) return;
    const double s = std::sqrt(disc);
    y[n++] = (-b + s) / 2;
    y[n++] = (-b - s) / 2;
  };
  const double m = LargestCubicRoot(p, p * p / 4 - r, -q * q / 8);
  if (!(m > 1e-14 * (std::abs(p) + std::sqrt(std::abs(r)) + 1e-300))) {
    // q ~ 0: the biquadratic y^4 + p y^2 + r.
    double disc = p * p - 4 * r;
    if (disc < 0) return 0;
    for (const double z : {(-p + std::sqrt(disc)) / 2, (-p - std::sqrt(disc)) / 2}) {
      if (z < 0) continue;
      y[n++] = std::sqrt(z);
      y[n++] = -std::sqrt(z);
    }
  } else {
    const double s = std::sqrt(2 * m);
    quadratic(s, p / 2 + m - q / (2 * s));
    quadratic(-s, p / 2 + m + q / (2 * s));
  }
  for (int i = 0; i < n; ++i) {
    double x = y[i] - A / 4;
    for (int k = 0; k < 2; ++k) {
      const double f = (((c[4] * x + c[3]) * x + c[2]) * x + c[1]) * x + c[0];
      const double df = ((4 * c[4] * x + 3 * c[3]) * x + 2 * c[2]) * x + c[1];
      if (df != 0) x -= f / df;
    }
    roots[i] = x;
  }
  return n;
}

// Coefficients (ascending) of the product of two polynomials.
template <int NA, int NB>
std::array<double, NA + NB - 1> Mul(const std::array<double, NA>& a,
                                    const std::array<double, NB>& b) {
  std::array<double, NA + NB - 1> out{};
  for (int i = 0; i < NA; ++i)
    for (int j = 0; j < NB; ++j) out[i + j] += a[i] * b[j];
  return out;
}

// An orthonormal frame from two edges of a triangle (columns: e1, n x e1, n).
// NaN when the triangle is degenerate (collinear or coincident points): Eigen's normalized()
// would give zero columns, a finite matrix that is not a rotation.
Eigen::Matrix3d TriangleFrame(const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  Eigen::Matrix3d F;
  const Eigen::Vector3d n = e1.cross(e2);
  if (!(n.norm() > 1e-9 * e1.norm() * e2.norm()))
    return Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const Eigen::Vector3d x = e1.normalized();
  const Eigen::Vector3d z = n.normalized();
  F.col(0) = x;
  F.col(1) = z.cross(x);
  F.col(2) = z;
  return F;
}

double WrapRad(double a) {
  a = std::fmod(a, 2 * kPi);
  if (a <= -kPi) a += 2 * kPi;
  if (a > kPi) a -= 2 * kPi;
  return a;
}

}  // namespace

namespace {

// SolveP3P with unit bearings and the world triangle's frame (TriangleFrame of X2 - X1, X3 - X1)
// given (the acquirer computes it once per ordered beacon triple).
int SolveP3PWithFrame(const std::array<Eigen::Vector3d, 3>& unit_bearings,
                      const std::array<Eigen::Vector3d, 3>& points, const Eigen::Matrix3d& Fw,
                      std::array<Eigen::Matrix3d, 4>* R, std::array<Eigen::Vector3d, 4>* t) {
  const Eigen::Vector3d &f1 = unit_bearings[0], &f2 = unit_bearings[1], &f3 = unit_bearings[2];
  const double b = (points[0] - points[2]).norm();
  if (!(b > 0) || !Fw.allFinite()) return 0;
  // Scaled so that b = 1 (the distances are scaled back below).
  const double a2 = (points[1] - points[2]).squaredNorm() / (b * b);
  const double c2 = (points[0] - points[1]).squaredNorm() / (b * b);
  const double ca = f2.dot(f3), cb = f1.dot(f3), cg = f1.dot(f2);
  // s2 = u s1, s3 = v s1; the law of cosines on the three sides gives u = N(v) / D(v) and the
  // quartic b^2 N^2 - 2 b^2 cg N D + (b^2 - c^2 K) D^2 = 0 with K(v) = 1 + v^2 - 2 cb v (b = 1).
  const std::array<double, 3> K = {1, -2 * cb, 1};
  const std::array<double, 3> N = {1 + a2 - c2, -2 * (a2 - c2) * cb, -1 + a2 - c2};
  const std::array<double, 2> D = {2 * cg, -2 * ca};
  const auto NN = Mul<3, 3>(N, N);
  const auto ND = Mul<3, 2>(N, D);
  const auto DD = Mul<2, 2>(D, D);
  const auto KDD = Mul<3, 3>(K, DD);
  double q[5];
  for (int i = 0; i < 5; ++i)
    q[i] = NN[i] - 2 * cg * (i < 4 ? ND[i] : 0) + (i < 3 ? DD[i] : 0) - c2 * KDD[i];
  double v[4];
  const int nv = QuarticRoots(q, v);
  int out = 0;
  for (int i = 0; i < nv; ++i) {
    if (!(v[i] > 0)) continue;
    const double k = (v[i] - 2 * cb) * v[i] + 1;
    const double d = D[0] + D[1] * v[i];
    if (!(k > 0) || std::abs(d) < 1e-12) continue;
    const double u = ((N[2] * v[i] + N[1]) * v[i] + N[0]) / d;
    if (!(u > 0)) continue;
    const double s1 = b / std::sqrt(k), s2 = u * s1, s3 = v[i] * s1;
    const Eigen::Vector3d P1 = s1 * f1, P2 = s2 * f2, P3 = s3 * f3;
    const Eigen::Matrix3d Fc = TriangleFrame(P2 - P1, P3 - P1);
    if (!Fc.allFinite()) continue;
    const Eigen::Matrix3d Ri = Fc * Fw.transpose();
    // Duplicate roots (a double root split by rounding) give the same pose: keep one.
    bool duplicate = false;
    for (int j = 0; j < out; ++j)
      if (((*R)[j] - Ri).cwiseAbs().maxCoeff() < 1e-9) duplicate = true;
    if (duplicate) continue;
    (*R)[out] = Ri;
    (*t)[out] = P1 - Ri * points[0];
    ++out;
  }
  return out;
}

}  // namespace

int SolveP3P(const std::array<Eigen::Vector3d, 3>& bearings,
             const std::array<Eigen::Vector3d, 3>& points, std::array<Eigen::Matrix3d, 4>* R,
             std::array<Eigen::Vector3d, 4>* t) {
  const std::array<Eigen::Vector3d, 3> f = {bearings[0].normalized(), bearings[1].normalized(),
                                            bearings[2].normalized()};
  return SolveP3PWithFrame(f, points, TriangleFrame(points[1] - points[0], points[2] - points[0]),
                           R, t);
}

const char* ToString(AcquisitionMethod m) {
  return m == AcquisitionMethod::kGuided ? "guided" : "exhaustive";
}

std::string ParseAcquisitionMethod(const std::string& name, AcquisitionMethod* method) {
  if (name == "guided") {
    *method = AcquisitionMethod::kGuided;
  } else if (name == "exhaustive") {
    *method = AcquisitionMethod::kExhaustive;
  } else {
    return "expected guided or exhaustive, got '" + name + "'";
  }
  return "";
}

std::string AcquisitionOptions::Check() const {
  std::string e;
  Visit(*this, FirstOptionError{&e});
  if (!e.empty()) return e;
  if (!(range_min_m < range_max_m))
    return "expected range_min_m < range_max_m, got " + FormatNumber(range_min_m) +
           " >= " + FormatNumber(range_max_m);
  if (!(elevation_min_deg < elevation_max_deg))
    return "expected elevation_min_deg < elevation_max_deg, got " +
           FormatNumber(elevation_min_deg) + " >= " + FormatNumber(elevation_max_deg);
  return "";
}

std::string CheckAcquisitionWork(const AcquisitionOptions& o, size_t beacons) {
  const double n = static_cast<double>(beacons), m = o.max_candidates;
  if (m * m * n * n <= kMaxPairTests) return "";
  return "expected max_candidates of at most " +
         FormatNumber(std::floor(std::sqrt(kMaxPairTests) / std::max(1.0, n))) + " with " +
         FormatNumber(n) + " beacons (its pair tables grow as candidates^2 x beacons^2), got " +
         FormatNumber(m);
}

std::string AcquisitionOptionsMarkdown() {
  std::vector<OptionDoc> docs;
  docs.push_back({"acquisition.method", "guided", "guided or exhaustive",
                  "hypotheses ranked and pruned by the envelope, or every triple (the reference)"});
  AppendDeclaredOptionDocs<AcquisitionOptions>("acquisition.", &docs);
  return OptionsMarkdownTable(docs);
}

std::string SetAcquisitionOption(AcquisitionOptions* o, const std::string& key, double value) {
  return SetDeclaredOption(o, key, value, "method");
}

std::map<std::string, double> AcquisitionOptionValues(const AcquisitionOptions& o) {
  return DeclaredOptionValues(o);
}

// ---------------------------------------------------------------------------------------------
// The acquirer.

namespace {

// Whether the angle atan2(a, b) is within `half` of `centre` (degrees), without the atan2:
// cos(angle - centre) >= cos(half), i.e. b cos(centre) + a sin(centre) >= cos(half) |(a, b)|.
struct AngleTest {
  double c = 1, s = 0, cos_half = -2;  // cos_half <= -1: any angle
  static AngleTest Of(double centre_deg, double half_deg) {
    AngleTest t;
    t.c = std::cos(DegToRad(centre_deg));
    t.s = std::sin(DegToRad(centre_deg));
    t.cos_half = half_deg >= 180 ? -2.0 : std::cos(DegToRad(half_deg));
    return t;
  }
  bool Holds(double a, double b) const {
    return cos_half <= -1 || b * c + a * s >= cos_half * std::hypot(a, b);
  }
};

// The relative attitude box (deg), psi, theta, phi: centre and half width.
struct AttitudeBox {
  double centre[3] = {0, 0, 0}, half[3] = {0, 0, 0};
  AngleTest test[3];
  void Prepare() {
    for (int i = 0; i < 3; ++i) test[i] = AngleTest::Of(centre[i], half[i]);
  }
  bool operator==(const AttitudeBox& o) const {
    for (int i = 0; i < 3; ++i)
      if (centre[i] != o.centre[i] || half[i] != o.half[i]) return false;
    return true;
  }
};

// The envelope sampled into per-pair and per-triple tables (see acquisition.h).
struct EnvelopeTables {
  AttitudeBox box;
  int n = 0;
  std::vector<double> dir_centre, dir_half;  // n * n, radians (half >= pi: any direction)
  std::vector<double> len_lo, len_hi;        // n * n, px
  std::vector<float> ratio_lo, ratio_hi;     // n * n * n: log(|b - a| / |c - a|)
  std::vector<char> seen;                    // n * n: the pair was ever in the image together
};

struct Hypothesis {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // camera_from_tanker
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  int inliers = 0, predicted = 0;
  double cost = std::numeric_limits<double>::infinity();
  double max_residual = 0;
  int tight = 0;  // beacons within early_stop_px
  // At the detector's sigma: sum over the beacons in the image of min(d^2 / sigma^2, tau^2)
  // (MSAC), and how many are within tau sigma (tau^2 = chi2inv_2(0.999)).
  double fine = std::numeric_limits<double>::infinity();
  int explained = 0;
  bool valid = false;
  bool Better(const Hypothesis& o) const {
    return inliers > o.inliers || (inliers == o.inliers && cost < o.cost);
  }
  // More beacons explained to the noise, then the lower MSAC cost.
  bool FineBetter(const Hypothesis& o) const {
    return explained > o.explained || (explained == o.explained && fine < o.fine);
  }
};

// The state of one guided search: the best and the runner-up (a different pose), the most beacons
// a refined hypothesis paired, and whether to stop.
struct GuidedSearch {
  AcquisitionResult res;
  Hypothesis best, runner;
  Pose best_pose, runner_pose;
  int best_coarse = 0;
  bool stop = false;
};

// The search's answer from its best hypothesis.
void Report(const Hypothesis& best, const Pose& pose, AcquisitionResult* res) {
  res->found = true;
  res->pose = pose;
  res->inliers = best.inliers;
  res->predicted = best.predicted;
  res->explained = best.explained;
}

}  // namespace

struct Acquirer::Impl {
  Intrinsics K;
  double pitch_deg = 0;
  std::vector<Eigen::Vector3d> beacons;
  AcquisitionOptions o;
  std::string error;
  Eigen::Matrix3d camera_from_uav;
  AngleTest elevation_test, azimuth_test;   // of the options' envelope
  std::vector<std::pair<int, int>> mirror;  // of the layout
  std::vector<int> mirror_of;               // beacon -> its mirror, or -1
  EnvelopeTables tables;
  bool has_tables = false;
  std::vector<Eigen::Matrix3d> world_frame;  // per ordered beacon triple (a, b, c)

  // Scratch, reused.
  std::vector<Eigen::Vector3d> bearing;
  std::vector<char> usable;
  std::vector<int> order, cand;
  std::vector<double> pair_len;     // M * M, px
  std::vector<std::uint64_t> succ;  // (p * M + q) * n + a -> the b's
  std::vector<int> grid_start, grid_items;
  int grid_w = 0, grid_h = 0;
  double grid_cell = 8;
  std::vector<int> match;  // per beacon: the matched point (verification), -1
  std::vector<int> votes;  // exhaustive: n * N

  const std::vector<Eigen::Vector2d>* pts = nullptr;
  double sigma_px = 1.0;  // the detector's, for the fine score

  AttitudeBox BoxFor(const AttitudePrior* prior) const;
  // The envelope's tables (acquisition.h "pruning"): its sampled poses, then the pair and
  // triple tables from their projections, then the spread of each pair's direction.
  void BuildTables(const AttitudeBox& box);
  std::vector<Pose> SampleEnvelope(const AttitudeBox& box) const;
  void DirectionSpreads(const std::vector<Eigen::Vector2d>& all_uv,
                        const std::vector<char>& all_in);
  bool InEnvelope(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const AttitudeBox& box) const;
  // The tanker's origin (camera frame) in front and within the image widened by a tenth of its
  // size each side (pinhole): the tanker whose beacons are seen is in view.
  bool OriginNearImage(const Eigen::Vector3d& origin_camera) const;
  void BuildGrid();
  // Scores a pose; fills `match` with the per-beacon points.
  // need > 0: stop as soon as fewer than `need` beacons can still be paired (h->valid false).
  void Verify(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, Hypothesis* h, int need = 0);
  // LM on the hypothesis' pairs, re-verified; true when it did not get worse.
  bool Refine(Hypothesis* h);
  Pose ToPose(const Hypothesis& h) const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<3, 3>(0, 0) = h.R;
    m.block<3, 1>(0, 3) = h.t;
    return PoseFromCameraFromTanker(m, pitch_deg);
  }
  bool Distinct(const Pose& a, const Pose& b) const {
    const Eigen::Matrix<double, 6, 1> d = PoseDifference(a, b);
    return d.head<3>().norm() > o.distinct_m || d.tail<3>().cwiseAbs().maxCoeff() > o.distinct_deg;
  }
  // The guided search in named steps (acquisition.h): candidates (how many), their pair tables,
  // the order without scores, the progressive triples, one pose considered.
  AcquisitionResult Guided(const std::vector<double>& scores, const AttitudeBox& box);
  int RankCandidates(const std::vector<double>& scores);
  void BuildPairTables();
  void OrderByPairDegree();
  void SearchTriples(const AttitudeBox& box, GuidedSearch* g);
  void Consider(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const AttitudeBox& box,
                GuidedSearch* g);
  // The noise margin of a point in the pair tables: half the gate (two points' errors add to at
  // most a gate along a pair).
  double TableNoise() const { return o.gate_px / 2; }
  AttitudeBox last_box;  // of the last search
  bool PoseInEnvelope(const Pose& p) const {
    const Eigen::Matrix4d M = CameraFromTanker(p, pitch_deg);
    return InEnvelope(M.block<3, 3>(0, 0), M.block<3, 1>(0, 3), last_box);
  }
  AcquisitionResult Exhaustive();
  // The mirrored labelling of the best hypothesis' pairs, solved and verified.
  bool MirrorHypothesis(const Hypothesis& best, Hypothesis* out);
};

Acquirer::Acquirer(const Intrinsics& K, double pitch_deg,
                   std::vector<Eigen::Vector3d> beacons_tanker, const AcquisitionOptions& options,
                   std::string* error)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.K = K;
  m.pitch_deg = pitch_deg;
  m.beacons = std::move(beacons_tanker);
  m.o = options;
  m.camera_from_uav = CameraFromUav(pitch_deg).block<3, 3>(0, 0);
  m.elevation_test = AngleTest::Of((options.elevation_min_deg + options.elevation_max_deg) / 2,
                                   (options.elevation_max_deg - options.elevation_min_deg) / 2);
  m.azimuth_test = AngleTest::Of(0, options.azimuth_max_deg);
  m.error = options.Check();
  if (m.error.empty() && m.beacons.size() > static_cast<size_t>(kMaxAcquisitionBeacons))
    m.error = "acquisition: expected at most " + std::to_string(kMaxAcquisitionBeacons) +
              " beacons, got " + std::to_string(m.beacons.size());
  if (m.error.empty() && m.beacons.size() < 3) m.error = "acquisition: expected at least 3 beacons";
  m.mirror = MirrorPairs(m.beacons);
  m.mirror_of.assign(m.beacons.size(), -1);
  for (const auto& [i, j] : m.mirror) {
    m.mirror_of[i] = j;
    m.mirror_of[j] = i;
  }
  if (m.error.empty()) {
    const int n = static_cast<int>(m.beacons.size());
    m.world_frame.resize(static_cast<size_t>(n) * n * n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int c = 0; c < n; ++c)
          m.world_frame[(a * n + b) * n + c] =
              TriangleFrame(m.beacons[b] - m.beacons[a], m.beacons[c] - m.beacons[a]);
  }
  // The envelope's tables without an INS attitude, once (about 10 ms for 7 beacons).
  if (m.error.empty()) m.BuildTables(m.BoxFor(nullptr));
  if (error) *error = m.error;
}

Acquirer::~Acquirer() = default;

const AcquisitionOptions& Acquirer::options() const { return impl_->o; }

AttitudeBox Acquirer::Impl::BoxFor(const AttitudePrior* prior) const {
  AttitudeBox box;
  for (int i = 0; i < 3; ++i) box.half[i] = o.attitude_max_deg;
  box.Prepare();
  if (!prior) return box;
  const double p[3] = {prior->psi, prior->theta, prior->phi};
  for (int i = 0; i < 3; ++i) {
    if (!(prior->sigma_deg[i] > 0)) continue;
    const double lo =
        std::max(-o.attitude_max_deg, p[i] - o.prior_attitude_sigmas * prior->sigma_deg[i]);
    const double hi =
        std::min(o.attitude_max_deg, p[i] + o.prior_attitude_sigmas * prior->sigma_deg[i]);
    if (!(lo < hi)) continue;  // the INS contradicts the envelope: keep the envelope
    box.centre[i] = (lo + hi) / 2;
    box.half[i] = (hi - lo) / 2;
  }
  box.Prepare();
  return box;
}

std::vector<Pose> Acquirer::Impl::SampleEnvelope(const AttitudeBox& box) const {
  // Its corners and seeded random poses (deterministic).
  std::vector<Pose> poses;
  const double lr0 = std::log(o.range_min_m), lr1 = std::log(o.range_max_m);
  const double e0 = o.elevation_min_deg, e1 = o.elevation_max_deg, az = o.azimuth_max_deg;
  const auto make = [&](double r, double el, double a, double psi, double th, double ph) {
    const double ce = std::cos(DegToRad(el));
    Pose p;
    p.x = r * ce * std::sin(DegToRad(a));
    p.y = r * ce * std::cos(DegToRad(a));
    p.z = r * std::sin(DegToRad(el));
    p.psi = psi;
    p.theta = th;
    p.phi = ph;
    poses.push_back(p);
  };
  for (int c = 0; c < 64; ++c) {
    const auto pick = [&](int bit, double lo, double hi) { return (c >> bit) & 1 ? hi : lo; };
    make(pick(0, o.range_min_m, o.range_max_m), pick(1, e0, e1), pick(2, -az, az),
         pick(3, box.centre[0] - box.half[0], box.centre[0] + box.half[0]),
         pick(4, box.centre[1] - box.half[1], box.centre[1] + box.half[1]),
         pick(5, box.centre[2] - box.half[2], box.centre[2] + box.half[2]));
  }
  // Only poses with the tanker's origin near the image (OriginNearImage) are the envelope's.
  poses.erase(
      std::remove_if(poses.begin(), poses.end(),
                     [&](const Pose& p) {
                       return !OriginNearImage(CameraFromTanker(p, pitch_deg).block<3, 1>(0, 3));
                     }),
      poses.end());
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int tries = 0, kept = 0; kept < 4000 && tries < 200000; ++tries) {
    const double r = std::exp(lr0 + (lr1 - lr0) * U(rng));
    const double el = e0 + (e1 - e0) * U(rng), a = -az + 2 * az * U(rng);
    double att[3];
    for (int i = 0; i < 3; ++i) att[i] = box.centre[i] + box.half[i] * (2 * U(rng) - 1);
    make(r, el, a, att[0], att[1], att[2]);
    if (OriginNearImage(CameraFromTanker(poses.back(), pitch_deg).block<3, 1>(0, 3)))
      ++kept;
    else
      poses.pop_back();
  }
  return poses;
}

void Acquirer::Impl::BuildTables(const AttitudeBox& box) {
  const int n = static_cast<int>(beacons.size());
  EnvelopeTables& T = tables;
  T.box = box;
  T.n = n;
  const std::vector<Pose> poses = SampleEnvelope(box);
  // The image, widened by a quarter each side (a light near the edge is still a light).
  const double mx = 0.25 * K.width, my = 0.25 * K.height;
  T.dir_centre.assign(n * n, 0);
  T.dir_half.assign(n * n, 0);
  T.len_lo.assign(n * n, std::numeric_limits<double>::infinity());
  T.len_hi.assign(n * n, 0);
  T.ratio_lo.assign(n * n * n, std::numeric_limits<float>::infinity());
  T.ratio_hi.assign(n * n * n, -std::numeric_limits<float>::infinity());
  T.seen.assign(n * n, 0);
  // The projections of every sample (n points each, 4 MB at 64 beacons), for two passes: the
  // tables, then the directions' spread about their mean.
  const size_t S = poses.size();
  std::vector<Eigen::Vector2d> all_uv(S * n);
  std::vector<char> all_in(S * n);
  std::vector<Eigen::Vector2d> dir_sum(n * n, Eigen::Vector2d::Zero());
  // The ratio tables cost n^3 per sample: beyond 16 beacons they are left open (no pruning).
  const bool ratios = n <= 16;
  for (size_t si = 0; si < S; ++si) {
    const Eigen::Matrix4d M = CameraFromTanker(poses[si], pitch_deg);
    Eigen::Vector2d* uv = &all_uv[si * n];
    char* in = &all_in[si * n];
    for (int b = 0; b < n; ++b) {
      const Projection pr = Project(K, M, beacons[b]);
      in[b] = pr.in_front && pr.depth > 0.1 && pr.uv.x() > -mx && pr.uv.x() < K.width + mx &&
              pr.uv.y() > -my && pr.uv.y() < K.height + my;
      uv[b] = pr.uv;
    }
    for (int a = 0; a < n; ++a) {
      if (!in[a]) continue;
      for (int b = 0; b < n; ++b) {
        if (b == a || !in[b]) continue;
        const Eigen::Vector2d d = uv[b] - uv[a];
        const double len = d.norm();
        const int ab = a * n + b;
        T.seen[ab] = 1;
        T.len_lo[ab] = std::min(T.len_lo[ab], len);
        T.len_hi[ab] = std::max(T.len_hi[ab], len);
        if (len > 0) dir_sum[ab] += d / len;
        for (int c = 0; c < n && ratios; ++c) {
          if (c == a || c == b || !in[c]) continue;
          const double lc = (uv[c] - uv[a]).norm();
          if (!(len > 0 && lc > 0)) continue;
          const float r = static_cast<float>(std::log(len / lc));
          float& lo = T.ratio_lo[ab * n + c];
          float& hi = T.ratio_hi[ab * n + c];
          lo = std::min(lo, r);
          hi = std::max(hi, r);
        }
      }
    }
  }
  if (!ratios) {
    std::fill(T.ratio_lo.begin(), T.ratio_lo.end(), -std::numeric_limits<float>::infinity());
    std::fill(T.ratio_hi.begin(), T.ratio_hi.end(), std::numeric_limits<float>::infinity());
  }
  for (int ab = 0; ab < n * n; ++ab)
    T.dir_centre[ab] = std::atan2(dir_sum[ab].y(), dir_sum[ab].x());
  DirectionSpreads(all_uv, all_in);
  has_tables = true;
}

void Acquirer::Impl::DirectionSpreads(const std::vector<Eigen::Vector2d>& all_uv,
                                      const std::vector<char>& all_in) {
  EnvelopeTables& T = tables;
  const int n = T.n;
  const size_t S = all_uv.size() / n;
  std::vector<double> spread(n * n, -1);  // the largest |direction - mean direction|
  for (size_t si = 0; si < S; ++si) {
    const Eigen::Vector2d* uv = &all_uv[si * n];
    const char* in = &all_in[si * n];
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n && in[a]; ++b) {
        if (b == a || !in[b]) continue;
        const Eigen::Vector2d d = uv[b] - uv[a];
        if (!(d.norm() > 0)) continue;
        const int ab = a * n + b;
        spread[ab] =
            std::max(spread[ab], std::abs(WrapRad(std::atan2(d.y(), d.x()) - T.dir_centre[ab])));
      }
  }
  for (int ab = 0; ab < n * n; ++ab)
    T.dir_half[ab] =
        T.seen[ab] && spread[ab] >= 0 ? spread[ab] + DegToRad(o.direction_margin_deg) : 2 * kPi;
}

bool Acquirer::Impl::OriginNearImage(const Eigen::Vector3d& origin_camera) const {
  if (!(origin_camera.z() > 0)) return false;
  const double u = K.fx * origin_camera.x() / origin_camera.z() + K.cx;
  const double v = K.fy * origin_camera.y() / origin_camera.z() + K.cy;
  return u > -0.1 * K.width && u < 1.1 * K.width && v > -0.1 * K.height && v < 1.1 * K.height;
}

bool Acquirer::Impl::InEnvelope(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                const AttitudeBox& box) const {
  if (!OriginNearImage(t)) return false;
  const Eigen::Vector3d p = camera_from_uav.transpose() * t;
  const double r = p.norm();
  if (!(r >= o.range_min_m && r <= o.range_max_m)) return false;
  const double horizontal = std::hypot(p.x(), p.y());
  if (!elevation_test.Holds(p.z(), horizontal) || !azimuth_test.Holds(p.x(), p.y())) return false;
  const Eigen::Matrix3d Ru = camera_from_uav.transpose() * R;
  // psi = atan2(-R01, R11), theta = atan2(R21, hypot(R20, R22)), phi = atan2(-R20, R22).
  return box.test[0].Holds(-Ru(0, 1), Ru(1, 1)) &&
         box.test[1].Holds(Ru(2, 1), std::hypot(Ru(2, 0), Ru(2, 2))) &&
         box.test[2].Holds(-Ru(2, 0), Ru(2, 2));
}

void Acquirer::Impl::BuildGrid() {
  const std::vector<Eigen::Vector2d>& P = *pts;
  grid_cell = std::max(4.0, o.gate_px);
  // Points outside the image (a recorded frame's undistorted points can be) go to the border
  // cells; the lookup compares the true distances.
  grid_w = std::max(1, static_cast<int>(std::ceil((K.width + 2.0) / grid_cell)));
  grid_h = std::max(1, static_cast<int>(std::ceil((K.height + 2.0) / grid_cell)));
  const auto cell = [&](const Eigen::Vector2d& q) {  // clamped before the cast (any finite q)
    const int cx = static_cast<int>(
        std::clamp(std::floor((q.x() + 1.0) / grid_cell), 0.0, static_cast<double>(grid_w - 1)));
    const int cy = static_cast<int>(
        std::clamp(std::floor((q.y() + 1.0) / grid_cell), 0.0, static_cast<double>(grid_h - 1)));
    return cy * grid_w + cx;
  };
  grid_start.assign(grid_w * grid_h + 1, 0);
  for (const auto& q : P)
    if (q.allFinite()) ++grid_start[cell(q) + 1];
  for (int i = 0; i < grid_w * grid_h; ++i) grid_start[i + 1] += grid_start[i];
  grid_items.assign(grid_start.back(), 0);
  std::vector<int> fill(grid_start.begin(), grid_start.end() - 1);
  for (int i = 0; i < static_cast<int>(P.size()); ++i)
    if (P[i].allFinite()) grid_items[fill[cell(P[i])]++] = i;
}

void Acquirer::Impl::Verify(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, Hypothesis* h,
                            int need) {
  const std::vector<Eigen::Vector2d>& P = *pts;
  const int n = static_cast<int>(beacons.size());
  const double g2 = o.gate_px * o.gate_px;
  h->R = R;
  h->t = t;
  h->inliers = h->predicted = 0;
  h->cost = 0;
  h->max_residual = 0;
  h->tight = 0;
  h->fine = 0;
  h->explained = 0;
  h->valid = true;
  const double s2 = sigma_px * sigma_px;
  match.assign(n, -1);
  // The nearest point is looked for as far as the fine score can use it (tau sigma), the pairs
  // only within the gate.
  const int reach =
      static_cast<int>(std::ceil(std::max(o.gate_px, std::sqrt(kTau2) * sigma_px) / grid_cell));
  int misses = 0;
  for (int b = 0; b < n; ++b) {
    if (need > 0 && n - misses < need) {
      h->valid = false;
      return;
    }
    ++misses;  // until paired below
    const Eigen::Vector3d pc = R * beacons[b] + t;
    if (!(pc.z() > 0)) continue;
    double uv[2];
    PixelFromCamera(K, pc.data(), uv);
    if (!(uv[0] >= -0.5 && uv[0] < K.width - 0.5 && uv[1] >= -0.5 && uv[1] < K.height - 0.5))
      continue;
    ++h->predicted;
    const int cx = static_cast<int>(std::floor((uv[0] + 1.0) / grid_cell));
    const int cy = static_cast<int>(std::floor((uv[1] + 1.0) / grid_cell));
    double best = g2, nearest = std::numeric_limits<double>::infinity();
    int best_i = -1;
    for (int y = std::max(0, cy - reach); y <= std::min(grid_h - 1, cy + reach); ++y)
      for (int x = std::max(0, cx - reach); x <= std::min(grid_w - 1, cx + reach); ++x)
        for (int k = grid_start[y * grid_w + x]; k < grid_start[y * grid_w + x + 1]; ++k) {
          const int i = grid_items[k];
          const double d2 =
              (P[i].x() - uv[0]) * (P[i].x() - uv[0]) + (P[i].y() - uv[1]) * (P[i].y() - uv[1]);
          nearest = std::min(nearest, d2);
          if (d2 <= best) {
            best = d2;
            best_i = i;
          }
        }
    h->fine += std::min(nearest / s2, kTau2);
    h->explained += nearest <= kTau2 * s2;
    if (best_i >= 0) {
      --misses;
      ++h->inliers;
      match[b] = best_i;
      h->max_residual = std::max(h->max_residual, std::sqrt(best));
      h->tight += best <= o.early_stop_px * o.early_stop_px;
    }
    h->cost += best;
  }
}

bool Acquirer::Impl::Refine(Hypothesis* h) {
  Verify(h->R, h->t, h);
  const Hypothesis original = *h;
  LmPoseOptions lm;
  lm.max_iterations = 20;
  const double limit2 = kTau2 * sigma_px * sigma_px;
  bool improved = false;
  // Up to three rounds: LM on the gated pairs (dropping the worst while it is beyond tau sigma: a
  // biased point must not bend the pose), then the gate again at the refined pose; another round
  // when that pairs more beacons (a P3P pose from a narrow triangle gates few of them at first).
  for (int round = 0; round < 3; ++round) {
    std::vector<Match> pairs;
    for (int b = 0; b < static_cast<int>(match.size()); ++b) {
      if (match[b] < 0) continue;
      bool taken = false;  // one point, one beacon
      for (const Match& m : pairs)
        if (m.point == match[b]) taken = true;
      if (!taken) pairs.push_back({b, match[b], 0.0});
    }
    if (static_cast<int>(pairs.size()) < std::max(4, o.min_inliers)) break;
    Pose start = ToPose(*h), refined;
    bool solved = true;
    for (int drop = 0;; ++drop) {
      if (!SolveLmPose(K, pitch_deg, beacons, *pts, pairs, start, lm, &refined)) {
        solved = false;
        break;
      }
      if (drop == 2 || static_cast<int>(pairs.size()) <= std::max(4, o.min_inliers)) break;
      const Eigen::Matrix4d M = CameraFromTanker(refined, pitch_deg);
      size_t worst = 0;
      double worst2 = -1;
      for (size_t k = 0; k < pairs.size(); ++k) {
        const Projection p = Project(K, M, beacons[pairs[k].beacon]);
        const double d2 = p.in_front ? (p.uv - (*pts)[pairs[k].point]).squaredNorm()
                                     : std::numeric_limits<double>::infinity();
        if (d2 > worst2) {
          worst2 = d2;
          worst = k;
        }
      }
      if (worst2 <= limit2) break;
      pairs.erase(pairs.begin() + static_cast<long>(worst));
      start = refined;
    }
    if (!solved) break;
    const Eigen::Matrix4d M = CameraFromTanker(refined, pitch_deg);
    Hypothesis r;
    Verify(M.block<3, 3>(0, 0), M.block<3, 1>(0, 3), &r);  // `match` is r's now
    if (!(r.FineBetter(*h) || (r.explained == h->explained && r.fine <= h->fine))) break;
    const bool more = r.inliers > h->inliers;
    *h = r;
    improved = true;
    if (!more) break;
  }
  if (!improved) *h = original;
  Verify(h->R, h->t, h);  // `match` of the result
  return improved;
}

bool Acquirer::Impl::MirrorHypothesis(const Hypothesis& best, Hypothesis* out) {
  Verify(best.R, best.t, out);
  std::vector<Match> pairs;
  for (int b = 0; b < static_cast<int>(match.size()); ++b)
    if (match[b] >= 0 && mirror_of[b] >= 0) pairs.push_back({mirror_of[b], match[b], 0.0});
  if (static_cast<int>(pairs.size()) < std::max(4, o.min_inliers)) return false;
  // P3P on the widest three of the mirrored pairs, then LM on all of them.
  std::array<int, 3> pick = {0, 1, 2};
  double widest = -1;
  const int np = static_cast<int>(pairs.size());
  for (int i = 0; i < np; ++i)
    for (int j = i + 1; j < np; ++j)
      for (int k = j + 1; k < np; ++k) {
        const Eigen::Vector2d a = (*pts)[pairs[i].point], b = (*pts)[pairs[j].point],
                              c = (*pts)[pairs[k].point];
        const double area = std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
        if (area > widest) {
          widest = area;
          pick = {i, j, k};
        }
      }
  std::array<Eigen::Vector3d, 3> f, X;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector2d xy;
    if (!NormalizedFromPixel(K, (*pts)[pairs[pick[k]].point], &xy)) return false;
    f[k] = Eigen::Vector3d(xy.x(), xy.y(), 1.0);
    X[k] = beacons[pairs[pick[k]].beacon];
  }
  std::array<Eigen::Matrix3d, 4> Rs;
  std::array<Eigen::Vector3d, 4> ts;
  const int ns = SolveP3P(f, X, &Rs, &ts);
  Hypothesis h;
  for (int s = 0; s < ns; ++s) {
    Hypothesis c;
    Verify(Rs[s], ts[s], &c);
    if (c.Better(h)) h = c;
  }
  if (!h.valid) return false;
  LmPoseOptions lm;
  lm.max_iterations = 20;
  Pose refined;
  if (!SolveLmPose(K, pitch_deg, beacons, *pts, pairs, ToPose(h), lm, &refined)) return false;
  const Eigen::Matrix4d M = CameraFromTanker(refined, pitch_deg);
  Verify(M.block<3, 3>(0, 0), M.block<3, 1>(0, 3), out);
  return true;
}

int Acquirer::Impl::RankCandidates(const std::vector<double>& scores) {
  const std::vector<Eigen::Vector2d>& P = *pts;
  const int N = static_cast<int>(P.size());
  order.resize(N);
  for (int i = 0; i < N; ++i) order[i] = i;
  if (scores.size() == P.size())
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return scores[a] > scores[b]; });
  cand.clear();
  for (const int i : order) {
    if (!usable[i]) continue;
    bool dup = false;
    for (const int c : cand)
      if ((P[c] - P[i]).squaredNorm() < kDedupePx * kDedupePx) dup = true;
    if (dup) continue;
    cand.push_back(i);
    if (static_cast<int>(cand.size()) >= o.max_candidates) break;
  }
  return static_cast<int>(cand.size());
}

void Acquirer::Impl::BuildPairTables() {
  const std::vector<Eigen::Vector2d>& P = *pts;
  const EnvelopeTables& T = tables;
  const int M = static_cast<int>(cand.size()), n = static_cast<int>(beacons.size());
  const double table_noise = TableNoise();
  pair_len.assign(M * M, 0);
  succ.assign(static_cast<size_t>(M) * M * n, 0);
  for (int p = 0; p < M; ++p)
    for (int q = 0; q < M; ++q) {
      if (p == q) continue;
      const Eigen::Vector2d d = P[cand[q]] - P[cand[p]];
      const double len = d.norm(), dir = std::atan2(d.y(), d.x());
      pair_len[p * M + q] = len;
      const double noise_dir = std::atan2(table_noise, std::max(len, 1e-9));
      std::uint64_t* s = &succ[(static_cast<size_t>(p) * M + q) * n];
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          const int ab = a * n + b;
          if (a == b || !T.seen[ab]) continue;
          if (len < T.len_lo[ab] * 0.95 - table_noise || len > T.len_hi[ab] * 1.05 + table_noise)
            continue;
          if (T.dir_half[ab] < kPi &&
              std::abs(WrapRad(dir - T.dir_centre[ab])) > T.dir_half[ab] + noise_dir)
            continue;
          s[a] |= std::uint64_t{1} << b;
        }
    }
}

void Acquirer::Impl::OrderByPairDegree() {
  const int M = static_cast<int>(cand.size()), n = static_cast<int>(beacons.size());
  std::vector<int> degree(M, 0);
  for (int p = 0; p < M; ++p)
    for (int q = 0; q < M; ++q)
      for (int a = 0; a < n && p != q; ++a)
        degree[p] += __builtin_popcountll(succ[(static_cast<size_t>(p) * M + q) * n + a]);
  std::vector<int> idx(M);
  for (int p = 0; p < M; ++p) idx[p] = p;
  std::stable_sort(idx.begin(), idx.end(), [&](int x, int y) { return degree[x] > degree[y]; });
  std::vector<int> reordered(M);
  for (int p = 0; p < M; ++p) reordered[p] = cand[idx[p]];
  cand = reordered;
}

void Acquirer::Impl::Consider(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                              const AttitudeBox& box, GuidedSearch* g) {
  if (!InEnvelope(R, t, box)) return;
  Hypothesis h;
  const int need = std::max(o.min_inliers, g->best_coarse - 1);
  Verify(R, t, &h, need);
  if (!h.valid || h.inliers < need) return;
  // A pose already refined (the same lights from another triple) is not refined again.
  const Pose raw = ToPose(h);
  if ((g->best.valid && !Distinct(raw, g->best_pose)) ||
      (g->runner.valid && !Distinct(raw, g->runner_pose)))
    return;
  ++g->res.refined;
  Refine(&h);
  if (!InEnvelope(h.R, h.t, box)) return;
  g->best_coarse = std::max(g->best_coarse, h.inliers);
  const Pose hp = ToPose(h);
  if (!g->best.valid || h.FineBetter(g->best)) {
    if (g->best.valid && Distinct(hp, g->best_pose)) {
      g->runner = g->best;
      g->runner_pose = g->best_pose;
    } else if (g->runner.valid && !Distinct(hp, g->runner_pose)) {
      g->runner = Hypothesis();
    }
    g->best = h;
    g->best_pose = hp;
    if (h.tight >= std::max(o.min_inliers + 1, h.predicted - 1)) {
      g->res.early_stop = true;
      g->stop = true;
    }
  } else if (Distinct(hp, g->best_pose) && (!g->runner.valid || h.FineBetter(g->runner))) {
    g->runner = h;
    g->runner_pose = hp;
  }
}

void Acquirer::Impl::SearchTriples(const AttitudeBox& box, GuidedSearch* g) {
  const EnvelopeTables& T = tables;
  const int M = static_cast<int>(cand.size()), n = static_cast<int>(beacons.size());
  const double table_noise = TableNoise();
  AcquisitionResult& res = g->res;
  std::array<Eigen::Matrix3d, 4> Rs;
  std::array<Eigen::Vector3d, 4> ts;
  for (int k = 2; k < M && !g->stop; ++k)
    for (int i = 0; i < k - 1 && !g->stop; ++i)
      for (int j = i + 1; j < k && !g->stop; ++j) {
        if (res.triples >= o.max_hypotheses) {  // the triples are bounded by the budget too
          res.budget_spent = true;
          g->stop = true;
          break;
        }
        ++res.triples;
        const std::uint64_t* sij = &succ[(static_cast<size_t>(i) * M + j) * n];
        const std::uint64_t* sik = &succ[(static_cast<size_t>(i) * M + k) * n];
        const std::uint64_t* sjk = &succ[(static_cast<size_t>(j) * M + k) * n];
        // The triangle's shape at each vertex: log(|ij| / |ik|), log(|jk| / |ji|),
        // log(|ki| / |kj|).
        const double lij = pair_len[i * M + j], lik = pair_len[i * M + k],
                     ljk = pair_len[j * M + k];
        const double lr = std::log(lij / lik), lr_j = std::log(ljk / lij),
                     lr_k = std::log(lik / ljk);
        const double lr_noise = table_noise / lij + table_noise / lik + 0.02;
        const double lr_noise_j = table_noise / ljk + table_noise / lij + 0.02;
        const double lr_noise_k = table_noise / lik + table_noise / ljk + 0.02;
        const std::array<Eigen::Vector3d, 3> f = {bearing[cand[i]], bearing[cand[j]],
                                                  bearing[cand[k]]};
        for (int a = 0; a < n && !g->stop; ++a) {
          std::uint64_t bs = sij[a];
          if (!bs || !sik[a]) continue;
          while (bs && !g->stop) {
            const int b = __builtin_ctzll(bs);
            bs &= bs - 1;
            std::uint64_t cs =
                sik[a] & sjk[b] & ~(std::uint64_t{1} << a) & ~(std::uint64_t{1} << b);
            while (cs && !g->stop) {
              const int c = __builtin_ctzll(cs);
              cs &= cs - 1;
              const int abc = (a * n + b) * n + c;
              if (lr < T.ratio_lo[abc] - lr_noise || lr > T.ratio_hi[abc] + lr_noise) continue;
              const int bca = (b * n + c) * n + a, cab = (c * n + a) * n + b;
              if (lr_j < T.ratio_lo[bca] - lr_noise_j || lr_j > T.ratio_hi[bca] + lr_noise_j ||
                  lr_k < T.ratio_lo[cab] - lr_noise_k || lr_k > T.ratio_hi[cab] + lr_noise_k)
                continue;
              if (res.hypotheses >= o.max_hypotheses) {
                res.budget_spent = true;
                g->stop = true;
                break;
              }
              ++res.hypotheses;
              const int ns = SolveP3PWithFrame(f, {beacons[a], beacons[b], beacons[c]},
                                               world_frame[abc], &Rs, &ts);
              for (int s = 0; s < ns && !g->stop; ++s) Consider(Rs[s], ts[s], box, g);
            }
          }
        }
      }
}

AcquisitionResult Acquirer::Impl::Guided(const std::vector<double>& scores,
                                         const AttitudeBox& box) {
  if (!has_tables || !(tables.box == box)) BuildTables(box);
  GuidedSearch g;
  if (RankCandidates(scores) < 3) return g.res;
  BuildPairTables();
  if (scores.size() != pts->size()) {
    // No ranking given: the candidates that pair with the most others as some beacon pair come
    // first (the beacons all pair with one another; a stray point pairs by chance).
    OrderByPairDegree();
    BuildPairTables();
  }
  SearchTriples(box, &g);
  if (!g.best.valid) return g.res;
  // The mirrored labelling, in case the search stopped before it.
  Hypothesis mh;
  if (!mirror.empty() && MirrorHypothesis(g.best, &mh) && mh.inliers >= o.min_inliers &&
      InEnvelope(mh.R, mh.t, box)) {
    const Pose mp = ToPose(mh);
    if (Distinct(mp, g.best_pose) && (!g.runner.valid || mh.FineBetter(g.runner))) {
      g.runner = mh;
      g.runner_pose = mp;
    }
  }
  Report(g.best, g.best_pose, &g.res);
  if (g.runner.valid) {
    g.res.has_runner_up = true;
    g.res.runner_up = g.runner_pose;
    g.res.runner_up_inliers = g.runner.inliers;
    g.res.runner_up_predicted = g.runner.predicted;
    g.res.runner_up_explained = g.runner.explained;
  }
  return g.res;
}

AcquisitionResult Acquirer::Impl::Exhaustive() {
  const std::vector<Eigen::Vector2d>& P = *pts;
  const int N = static_cast<int>(P.size()), n = static_cast<int>(beacons.size());
  AcquisitionResult res;
  votes.assign(static_cast<size_t>(n) * N, 0);
  Hypothesis best;
  std::array<Eigen::Matrix3d, 4> Rs;
  std::array<Eigen::Vector3d, 4> ts;
  bool stop = false;
  for (int i = 0; i < N && !stop; ++i) {
    if (!usable[i]) continue;
    for (int j = i + 1; j < N && !stop; ++j) {
      if (!usable[j]) continue;
      for (int k = j + 1; k < N && !stop; ++k) {
        if (!usable[k]) continue;
        const std::array<Eigen::Vector3d, 3> f = {bearing[i], bearing[j], bearing[k]};
        for (int a = 0; a < n && !stop; ++a)
          for (int b = 0; b < n && !stop; ++b)
            for (int c = 0; c < n && !stop; ++c) {
              if (a == b || a == c || b == c) continue;
              if (res.hypotheses >= o.max_hypotheses) {
                res.budget_spent = true;
                stop = true;
                break;
              }
              ++res.hypotheses;
              const int ns = SolveP3P(f, {beacons[a], beacons[b], beacons[c]}, &Rs, &ts);
              for (int s = 0; s < ns; ++s) {
                Hypothesis h;
                Verify(Rs[s], ts[s], &h);
                if (h.inliers < o.min_inliers) continue;
                for (int m = 0; m < n; ++m)
                  if (match[m] >= 0) ++votes[static_cast<size_t>(m) * N + match[m]];
                if (h.Better(best)) best = h;
              }
            }
      }
    }
  }
  if (!best.valid) return res;
  // Each beacon its most voted point (a point to one beacon: the higher vote wins).
  std::vector<Match> pairs;
  std::vector<int> owner(N, -1), owner_votes(N, 0);
  for (int m = 0; m < n; ++m) {
    int arg = -1, most = 0;
    for (int p = 0; p < N; ++p)
      if (votes[static_cast<size_t>(m) * N + p] > most) {
        most = votes[static_cast<size_t>(m) * N + p];
        arg = p;
      }
    if (arg < 0 || most <= owner_votes[arg]) continue;
    owner[arg] = m;
    owner_votes[arg] = most;
  }
  for (int p = 0; p < N; ++p)
    if (owner[p] >= 0) pairs.push_back({owner[p], p, 0.0});
  Pose pose = ToPose(best);
  LmPoseOptions lm;
  lm.max_iterations = 20;
  Pose refined;
  if (pairs.size() >= 4 && SolveLmPose(K, pitch_deg, beacons, P, pairs, pose, lm, &refined)) {
    const Eigen::Matrix4d Mr = CameraFromTanker(refined, pitch_deg);
    Hypothesis h;
    Verify(Mr.block<3, 3>(0, 0), Mr.block<3, 1>(0, 3), &h);
    if (!h.Better(best)) h = best;
    best = h;
    pose = ToPose(best);
  }
  Report(best, pose, &res);
  return res;
}

AcquisitionResult Acquirer::Search(const std::vector<Eigen::Vector2d>& points,
                                   const std::vector<double>& scores, const AttitudePrior* attitude,
                                   double sigma_px) {
  const auto t0 = Clock::now();
  Impl& m = *impl_;
  // The ranking's noise, floored at 0.1 px: a detector's nominal sigma is measured on clean
  // frames, and a light's centre on a textured hull is rarely better than that.
  m.sigma_px = std::max(0.1, sigma_px);
  AcquisitionResult res;
  if (!m.error.empty()) return res;
  m.pts = &points;
  const int N = static_cast<int>(points.size());
  m.bearing.resize(N);
  m.usable.assign(N, 0);
  for (int i = 0; i < N; ++i) {
    Eigen::Vector2d xy;
    if (points[i].allFinite() && NormalizedFromPixel(m.K, points[i], &xy)) {
      m.bearing[i] = Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
      m.usable[i] = 1;
    }
  }
  m.BuildGrid();
  m.last_box = m.BoxFor(attitude);
  res = m.o.method == AcquisitionMethod::kGuided ? m.Guided(scores, m.BoxFor(attitude))
                                                 : m.Exhaustive();
  res.t_ms = MsSince(t0);
  m.pts = nullptr;
  return res;
}

AcquiredEstimate Acquirer::Acquire(const MvrpEstimator& estimator,
                                   const std::vector<Eigen::Vector2d>& points,
                                   const std::vector<double>& scores, const AttitudePrior* attitude,
                                   const PointCovariances* cov) {
  const auto t0 = Clock::now();
  AcquiredEstimate out;
  out.search = Search(points, scores, attitude, estimator.options().sigma_px);
  out.estimate.status = FrameStatus::kLost;
  if (out.search.found) {
    out.estimate = estimator.Estimate(points, out.search.pose, 1, cov);
    if (UsableAsInitialValue(out.estimate.status)) {
      // The evidence rule (acquisition.h): enough beacons paired, few in the image unpaired.
      const Eigen::Matrix4d M = CameraFromTanker(out.estimate.pose, impl_->pitch_deg);
      int predicted = 0;
      for (const auto& b : impl_->beacons) predicted += Project(impl_->K, M, b).in_image;
      const int paired = static_cast<int>(out.estimate.pairs.size());
      const int unpaired_points = static_cast<int>(points.size()) - paired;
      if (paired < impl_->o.min_inliers + 1 ||
          std::min(predicted - paired, unpaired_points) > impl_->o.max_unexplained) {
        out.estimate.status = FrameStatus::kLost;
        out.t_ms = MsSince(t0);
        return out;
      }
    }
    const AcquisitionResult& r = out.search;
    if (UsableAsInitialValue(out.estimate.status) && r.has_runner_up) {
      const FrameEstimate other = estimator.Estimate(points, r.runner_up, 1, cov);
      if ((other.status == FrameStatus::kOk || other.status == FrameStatus::kUnavailable) &&
          other.pairs.size() >= out.estimate.pairs.size() &&
          impl_->Distinct(other.pose, out.estimate.pose) && impl_->PoseInEnvelope(other.pose)) {
        out.ambiguous = true;
        out.estimate.status = FrameStatus::kAmbiguous;
      }
    }
  }
  out.t_ms = MsSince(t0);
  return out;
}

}  // namespace mvrp
