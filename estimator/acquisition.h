// Acquisition: the relative pose from one frame's extracted points alone, with no initial value
// (the tracker of estimator/mvrp.h needs one within about a metre; paper §6). Hypothesis and
// verification over minimal sets, as beacon and LED trackers do:
//
//   candidates   the points ranked by what makes a point a light (the caller's score: brightness
//                of the V channel, then the detector's response; given order without scores),
//                points within 1.5 px of a better one dropped, the best max_candidates kept;
//   pruning      the receiver's envelope (the tanker ahead of and above the camera within a range
//                gate, its origin in view: within the image widened by a tenth each side,
//                its relative attitude within bounds, tighter with an INS attitude) is
//                sampled once into per-pair tables: for every ordered pair of beacons (a, b) the
//                image direction and length of b - a, for every ordered triple the ratio of the
//                lengths b - a and c - a. A pair of points (i, j) can be (a, b) only when its
//                direction and length are in (a, b)'s table, with a margin for the pixel noise
//                (gate_px); a triple only when its three pairs and its ratio are;
//   hypotheses   triples of candidates in progressive order (every triple among the best m before
//                the (m + 1)-th candidate is used), each against the ordered beacon triples the
//                tables allow: P3P (Grunert's quartic, solved in closed form and polished) gives up
//                to four poses; a pose outside the envelope is dropped;
//   verification every beacon projected; a beacon whose nearest point (of all the points) is within
//                gate_px counts. A pose with at least min_inliers such beacons (and no fewer than
//                one less than the best refined so far), not already refined, is refined by
//                Levenberg–Marquardt on its pairs (estimator/lm_pose.h) and scored at the
//                detector's sigma_px: the beacons it explains within tau sigma, tau^2 =
//                chi2inv_2(0.999), then the MSAC cost, the sum over the beacons it puts in the
//                image of min(d^2 / sigma^2, tau^2). The most explained, then the lowest, wins: a
//                pose bent to take in one biased point (all beacons within the gate, none within
//                the noise) loses to the one that explains the rest to the noise. Early stop: a
//                refined hypothesis that explains all the beacons it puts in the image but one
//                (at least min_inliers + 1) within early_stop_px; budget: max_hypotheses P3P calls,
//                and as many triples of points (reported when spent).
//   acceptance   the best hypothesis starts the MVRP estimator (matching, gross errors, LM, the
//                integrity test and statuses of estimator/mvrp.h), so a wrong lock is held to the
//                same test as a tracked frame. The symmetric layout's mirror: the runner-up
//                hypothesis with a different pose (beyond distinct_m or distinct_deg) is refined
//                the same way; when it also passes the residual test, stays in the envelope and
//                pairs as many beacons as the best does,
//                the frame is `ambiguous` (never ok, never chained). A mirror outside the envelope
//                (a roll of about 180 deg for this layout seen from below) is resolved by the
//                envelope itself.
//
// Evidence: a search over many hypotheses finds chance fits that one integrity test at its false-
// alarm rate does not expect (with every beacon dark, four hull corners can fit a wrong pose to
// the noise). So an acquired estimate is accepted only when it pairs at least min_inliers + 1
// beacons and leaves at most max_unexplained of the beacons it puts in the image unpaired, or at
// most max_unexplained of the points (a chance fit needs clutter to choose from: when nearly
// every point is paired, the pose is what the points say); else the frame is `lost`.
//
// The reference method (`exhaustive`, rpg_monocular_pose_estimator's): every triple of points
// against every ordered beacon triple, every P3P solution in front of the camera verified, and a
// vote for each (beacon, point) pair of every hypothesis with at least min_inliers beacons; each
// beacon takes its most voted point, and the hypothesis agreeing most with the votes starts the
// estimator. No ranking, no envelope, no early stop: only the budget bounds it.
//
// Not thread-safe (scratch buffers are reused): one Acquirer per chain.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "estimator/imaging_model.h"
#include "estimator/mvrp.h"

namespace mvrp {

enum class AcquisitionMethod { kGuided, kExhaustive };
const char* ToString(AcquisitionMethod m);  // "guided", "exhaustive"

struct AcquisitionOptions {
  AcquisitionMethod method = AcquisitionMethod::kGuided;  // scene key `method` (a name)
  // The chain's rule (sim/pipeline/detector_chain.h): whether acquisition runs at all (the scene's
  // default: on exactly when prior.source is none), and after how many frames without a usable
  // tracked result it runs again.
  bool enabled = false;
  int after_frames = 1;
  // The envelope: the tanker's origin in the UAV frame at range_min_m..range_max_m, its elevation
  // (above the UAV's X-Y plane) within elevation_min_deg..elevation_max_deg, its azimuth (from
  // Y_U toward X_U) within +-azimuth_max_deg; the relative attitude (psi, theta, phi) within
  // +-attitude_max_deg, and with an INS attitude also within prior_attitude_sigmas of its sigma.
  double range_min_m = 30;
  double range_max_m = 500;
  double elevation_min_deg = 0;
  double elevation_max_deg = 75;
  double azimuth_max_deg = 30;
  double attitude_max_deg = 20;
  double prior_attitude_sigmas = 4;
  double direction_margin_deg = 5;  // added to the sampled direction tables
  double gate_px = 4;               // verification gate and the tables' noise margin
  double early_stop_px = 1;
  int min_inliers = 4;
  int max_unexplained = 1;  // an acquired pose may leave this many beacons in its image unpaired
  int max_candidates = 40;
  int max_hypotheses = 100000;  // P3P calls
  double distinct_m = 2;        // two hypotheses are different poses beyond these
  double distinct_deg = 3;

  template <class O, class V>
  static void Visit(O& o, V&& v) {
    v("enabled", o.enabled, 0.0, true, 1.0,
      "acquisition on (default: on when prior.source is none)");
    v("after_frames", o.after_frames, 1.0, true, 1e6,
      "re-acquire after this many frames without a usable tracked result");
    v("range_min_m", o.range_min_m, 0.0, false, 1e5, "range gate: nearest tanker, m");
    v("range_max_m", o.range_max_m, 0.0, false, 1e5, "range gate: farthest tanker, m");
    v("elevation_min_deg", o.elevation_min_deg, -90.0, true, 90.0,
      "lowest elevation of the tanker above the UAV's X-Y plane, deg");
    v("elevation_max_deg", o.elevation_max_deg, -90.0, true, 90.0,
      "highest elevation of the tanker, deg");
    v("azimuth_max_deg", o.azimuth_max_deg, 0.0, false, 180.0,
      "largest azimuth of the tanker from Y_U, deg");
    v("attitude_max_deg", o.attitude_max_deg, 0.0, false, 180.0,
      "largest |psi|, |theta|, |phi| of the relative attitude, deg");
    v("prior_attitude_sigmas", o.prior_attitude_sigmas, 0.0, false, 100.0,
      "with an INS attitude: within this many of its sigma");
    v("direction_margin_deg", o.direction_margin_deg, 0.0, true, 180.0,
      "margin on the envelope's pair-direction tables, deg");
    v("gate_px", o.gate_px, 0.0, false, 1000.0, "verification gate, px");
    v("early_stop_px", o.early_stop_px, 0.0, true, 1000.0,
      "stop at a hypothesis explaining all visible beacons but one within this, px");
    v("min_inliers", o.min_inliers, 4.0, true, 1000.0, "fewest beacons a hypothesis must explain");
    v("max_unexplained", o.max_unexplained, 0.0, true, 1000.0,
      "an acquired pose leaving more beacons in its image and more points unpaired: lost");
    v("max_candidates", o.max_candidates, 3.0, true, 1000.0,
      "points ranked as lights that form hypotheses (guided)");
    v("max_hypotheses", o.max_hypotheses, 1.0, true, 1e9, "budget of P3P calls per frame");
    v("distinct_m", o.distinct_m, 0.0, false, 1e5,
      "hypotheses farther apart than this are different poses (mirror check), m");
    v("distinct_deg", o.distinct_deg, 0.0, false, 180.0,
      "hypotheses farther apart than this in any angle are different poses, deg");
  }
  // "" when valid, else the first problem ("expected ... for <key>, got ..."), including the
  // ordering of the range and elevation bounds.
  std::string Check() const;
};

// "" or why max_candidates is too many for this many beacons (the pair tables grow as
// max_candidates^2 x beacons^2; at most 1e8 such tests a frame).
std::string CheckAcquisitionWork(const AcquisitionOptions& o, size_t beacons);
// The documentation table of the acquisition keys (Markdown, `acquisition.` prefixed), with the
// method row.
std::string AcquisitionOptionsMarkdown();
// Scene keys (the names above; booleans as 0/1): "" or "expected ..., got ...".
std::string SetAcquisitionOption(AcquisitionOptions* o, const std::string& key, double value);
std::map<std::string, double> AcquisitionOptionValues(const AcquisitionOptions& o);
// "guided" or "exhaustive"; "" or the error.
std::string ParseAcquisitionMethod(const std::string& name, AcquisitionMethod* method);

// P3P (Grunert): the camera_from_world poses (R, t) with R X_k + t along bearing f_k (unit or not)
// for the three world points X_k. Up to four; returns how many were written. Degenerate input
// (collinear points, parallel bearings) gives none.
int SolveP3P(const std::array<Eigen::Vector3d, 3>& bearings,
             const std::array<Eigen::Vector3d, 3>& points, std::array<Eigen::Matrix3d, 4>* R,
             std::array<Eigen::Vector3d, 4>* t);

// An INS attitude: the relative attitude (deg) and its per-angle sigma (deg).
struct AttitudePrior {
  double psi = 0, theta = 0, phi = 0;
  double sigma_deg[3] = {0, 0, 0};
};

struct AcquisitionResult {
  bool found = false;  // a hypothesis with at least min_inliers beacons
  Pose pose;           // its pose (refined), when found
  int inliers = 0;     // beacons it explains within gate_px
  int predicted = 0;   // beacons it puts in the image
  int explained = 0;   // of those, within 3.7 sigma_px of a point (chi2inv_2(0.999))
  int hypotheses = 0;  // P3P calls
  int triples = 0;     // triples of points tried (guided)
  int refined = 0;     // hypotheses refined by LM
  bool budget_spent = false;
  bool early_stop = false;
  bool has_runner_up = false;  // a different pose with at least min_inliers (mirror check)
  Pose runner_up;
  int runner_up_inliers = 0, runner_up_predicted = 0, runner_up_explained = 0;
  double t_ms = 0;
};

// What acquisition made of a frame: the estimate from the best hypothesis (status as in
// estimator/mvrp.h, or ambiguous), and the search's counters.
struct AcquiredEstimate {
  FrameEstimate estimate;  // status kLost when nothing was found
  AcquisitionResult search;
  bool ambiguous = false;  // a different pose passed the residual test as well
  double t_ms = 0;         // search, refinement and integrity, all of it
};

class Acquirer {
 public:
  // *error (when non-null) is set and the acquirer refuses (Acquire finds nothing) when the
  // options are invalid or the layout has more than 64 beacons.
  Acquirer(const Intrinsics& K, double pitch_deg, std::vector<Eigen::Vector3d> beacons_tanker,
           const AcquisitionOptions& options, std::string* error = nullptr);
  ~Acquirer();
  Acquirer(const Acquirer&) = delete;
  Acquirer& operator=(const Acquirer&) = delete;

  // The search alone. points: pixels; scores: one per point, larger first (empty: given order);
  // attitude: an INS attitude or null.
  // sigma_px: the detector's nominal pixel noise (the refined hypotheses are ranked at it).
  AcquisitionResult Search(const std::vector<Eigen::Vector2d>& points,
                           const std::vector<double>& scores, const AttitudePrior* attitude,
                           double sigma_px = 1.0);
  // The search, then the estimator from its best hypothesis (and the mirror check).
  AcquiredEstimate Acquire(const MvrpEstimator& estimator,
                           const std::vector<Eigen::Vector2d>& points,
                           const std::vector<double>& scores, const AttitudePrior* attitude,
                           const PointCovariances* cov = nullptr);
  const AcquisitionOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mvrp
