// One detector's pipeline along a sequence of frames (§4.3): feature extraction on the V channel
// (step 3; or the points a source gives), then the MVRP estimator (steps 1-2, 4, 5) from the
// chain's initial value, and solvePnP on the same final correspondences. Frame 0 starts from the
// GPS/INS prior (PriorPose); the chain continues from an estimate UsableAsInitialValue
// (estimator/mvrp.h: ok, unavailable, unchecked); a lost, diverged or inconsistent frame carries
// its initial value forward. Under the paper's rule (estimator.integrity: 0) that is `ok`.
//
// Besides the vision registry, two references computed from the truth: `oracle` (the exact
// projections of the visible beacons) and `oracle-int` (the same rounded to whole pixels). They
// separate the error the detector adds from the error the estimator adds. The estimator gets the
// detector's nominal sigma_px (vision/detector.h; oracle 0.01 px, oracle-int 1/sqrt(12) px, the
// rounding's).
//
// A chain consumes one SourceFrame at a time (sim/pipeline/frame_source.h).
//
// Acquisition (estimator/acquisition.h; scene section `acquisition:`, on by default exactly when
// prior.source is none). The chain is `locked` after an ok frame and loses the lock after
// acquisition.after_frames frames in a row without a usable result. Acquisition runs on a frame
// when there is no start at all (no prior, nothing usable yet), or the chain is not locked and the
// tracked result is not ok, or it is locked and the tracked result is the after_frames-th unusable
// one in a row. The acquired estimate replaces the tracked one when it is ok and the tracked one is
// not, or it is usable and the tracked one is not (so a tracked solution that fails the integrity
// test gives way to an acquired one that passes), or there was no start. The first frame's
// acquisition takes the prior's attitude (an INS attitude) when there is a prior, and searches
// the envelope alone once more when that finds nothing usable (the INS may be what is wrong).
// Points are ranked for acquisition by the V channel's peak in the 3x3 pixels around them
// (brightness), then by the detector's own order (its response); given points keep their order.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "estimator/mvrp.h"
#include "sim/scene/calibration.h"
#include "sim/scene/scene.h"
#include "sim/scene/truth.h"
#include "vision/detector.h"

namespace mvrp {

class Detector;

struct SourceFrame;

// The §4.3 prior for the first frame: truth plus the scene's seeded GPS/INS noise.
Pose PriorPose(const Scene& scene, const Pose& truth);
// The acquisition's ranking of a detector's points (strongest first) on the V channel: the peak
// of the 3x3 pixels around each (0..255) plus a fraction for the detector's order.
void LightScores(const cv::Mat& v, const std::vector<FeaturePoint>& points,
                 std::vector<double>* scores);
// The start of a chain: PriorPose under prior.source truth_noise, nothing under none.
std::optional<Pose> StartPose(const Scene& scene, const Pose& truth);

// What one chain made of one frame.
struct ChainFrame {
  std::vector<Eigen::Vector2d> extracted;  // the detector's points (or the oracle's, or given)
  // Their covariances (px², vision/point_uncertainty.h), parallel to extracted; empty: every
  // point has the chain's sigma_px (oracles, points given without sigmas, a sigma_px override).
  std::vector<Eigen::Matrix2d> point_cov;
  double noise_dn = 0;  // the frame's pixel noise, DN (ImageNoiseDn; 0 without an image)
  std::vector<FeaturePoint> features;  // the detector's points as it gave them (empty: none)
  Pose initial;                        // the estimate chain's value going in (or acquisition's)
  FrameEstimate mvrp, pnp;
  bool has_estimate = true;  // false: no start and acquisition found nothing (no pose at all)
  bool acquisition_ran = false;
  bool acquired = false;   // the estimate came from acquisition
  int acq_hypotheses = 0;  // P3P calls of this frame's acquisition
  bool acq_budget_spent = false;
  double t_acq_ms = 0;
  int n_visible = 0, n_miss = 0;
  double t_fe_ms = 0;
};

class DetectorChain {
 public:
  // nullptr and *error when the detector name or its parameters are invalid. The scene is
  // referenced, not copied: it must outlive the chain.
  static std::unique_ptr<DetectorChain> Create(const Scene& scene, const std::string& name,
                                               const std::optional<Pose>& prior,
                                               std::string* error);
  // A chain named `name` whose points come from outside (an external detector's CSV): Step takes
  // the frame's given points. Its nominal pixel noise is the scene's detectors.NAME.sigma_px, else
  // the registry's default by name (1 px for a name the registry does not know).
  static std::unique_ptr<DetectorChain> CreateExternal(const Scene& scene, const std::string& name,
                                                       const std::optional<Pose>& prior);
  // A built-in detector on recorded frames: its points are undistorted to the calibration's
  // pinhole K (cv::undistortPoints) before the estimator sees them; the pixel noise is chosen as
  // for CreateExternal. `calibration` must outlive the chain.
  static std::unique_ptr<DetectorChain> CreateRecorded(const Scene& scene, const std::string& name,
                                                       const std::optional<Pose>& prior,
                                                       const Calibration* calibration,
                                                       std::string* error);
  ~DetectorChain();

  // Runs one frame: its V channel (or given points), its truth (for the oracles and N_miss). A
  // frame marked bad is stepped without points (its estimate carried forward as a lost frame's).
  const ChainFrame& Step(const SourceFrame& frame);
  // The same with the frame's base detection already made (by SharedBaseDetector, shared by every
  // chain of the same SharedBaseKey): the chain copies or refines those points instead of detecting
  // again. base_ms, the shared detection's time, is added to t_fe_ms, so each chain's t_fe_ms is
  // its own stage's cost plus the shared base's (what it would cost alone, without the repeat).
  const ChainFrame& Step(const SourceFrame& frame, const std::vector<FeaturePoint>* base_points,
                         double base_ms);
  // vision/detector.h SharedBaseKey of the chain's detector; "" when it has none to share (the
  // oracles, external points).
  std::string SharedBaseKey() const;
  Detector* SharedBaseDetector();
  // The same on given points (pixels); t_fe_ms is reported as the extraction time.
  const ChainFrame& StepPoints(const std::vector<Eigen::Vector2d>& points,
                               const std::vector<BeaconTruth>& truth, double t_fe_ms = 0);
  const std::string& name() const { return name_; }
  // The nominal pixel noise the chain's estimator uses.
  double sigma_px() const;

 private:
  struct Impl;
  DetectorChain() = default;
  // noise_dn: the frame's pixel noise when its source measured it (< 0: measured here).
  void Extract(const cv::Mat& v, double noise_dn, const std::vector<BeaconTruth>& truth,
               const std::vector<FeaturePoint>* base_points = nullptr, double base_ms = 0);
  // The acquisition rule above, after the tracked estimate of this frame.
  void MaybeAcquire();
  const ChainFrame& Estimate(const std::vector<BeaconTruth>& truth);
  std::string name_;
  std::unique_ptr<Impl> impl_;
  ChainFrame frame_;
};

// Names `--detectors all` expands to: the vision registry (paper's first) and the oracles.
std::vector<std::string> AllDetectorNames();
// Parses "a,b,c" or "all"; "" and *names on success, else the error.
std::string ParseDetectorList(const std::string& text, std::vector<std::string>* names);

}  // namespace mvrp
