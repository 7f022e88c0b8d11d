// Feature point extraction (§3): one interface for every corner detector and a registry by name.
//
// The MVRP pipeline (§4) takes the feature points of the V channel (vision/v_channel.h) as PFP
// candidates; which detector produces them is chosen by name in the scene file (`detectors:`) or on
// the command line. Registered names: the paper's `harris` (§3.1), `susan` (§3.2) and `fast`
// (§3.3, FAST-12), the OpenCV baselines `fast9-cv`, `harris-cv` and `shi-tomasi-cv`, and for each
// of them `<name>+subpix`, the same detector followed by the centroid refinement of
// vision/subpixel.h, and `<name>+fit`, followed by the model fit of a light of vision/beacon_fit.h.
//
// Pixel convention: OpenCV's, as stated in estimator/imaging_model.h (integer = pixel centre).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/point_uncertainty.h"

namespace mvrp {

// One extracted point: position (sub-pixel capable) and the detector's corner response (larger is
// stronger; units are the detector's own).
struct FeaturePoint {
  cv::Point2f pt;
  float response = 0;
  // The covariance of pt, px² (vision/point_uncertainty.h; cov_uu = 0: none assigned).
  float cov_uu = 0, cov_uv = 0, cov_vv = 0;
  // The +fit stage's own covariance of a refined point, px² (fit_uu = 0: not refined).
  float fit_uu = 0, fit_uv = 0, fit_vv = 0;
  float fit_excess = 0;  // the share of the fit's covariance that is model error (beacon_fit.h)
  // What the error model read: the light's apparent radius (px) and contrast (DN) at the point.
  float light_radius_px = 0, light_contrast = 0;
};

// Option values by key; booleans as 0/1, integers as whole numbers.
using DetectorParams = std::map<std::string, double>;

class Detector {
 public:
  virtual ~Detector() = default;
  // Registry name, e.g. "susan+subpix".
  virtual const std::string& name() const = 0;
  // v: CV_8UC1 V-channel image. Clears and fills *out, strongest first, at most max_points.
  // Reuses internal buffers across calls (no per-call large allocations after the first).
  virtual void Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) = 0;
  // Every resolved option value (for printing the resolved scene).
  virtual DetectorParams Params() const = 0;
  // A refinement stage (NAME+subpix, NAME+fit) starts from its base detector's points: base() is
  // that detector (nullptr for a base detector), and Detect is base()->Detect then Refine.
  virtual Detector* base() { return nullptr; }
  virtual void Refine(const cv::Mat& v, std::vector<FeaturePoint>* points) {
    (void)v, (void)points;
  }
  // Detect, then every point's covariance (vision/point_uncertainty.h): from the error model, on
  // the frame's noise noise_dn (ImageNoiseDn of v; a refinement stage reads it as
  // frame_noise_dn()), or sigma_px² I when the detector was given `sigma_px`.
  // `base_points` (optional): the points SharedBaseKey's detector found on v, computed once per
  // frame for every chain that shares them; then a base detector copies them and a stage refines
  // a copy (the same points as Detect, without detecting again).
  void Extract(const cv::Mat& v, double noise_dn, std::vector<FeaturePoint>* out,
               const std::vector<FeaturePoint>* base_points = nullptr);
  // Nominal per-axis pixel noise of the points (px): the `sigma_px` option every detector accepts,
  // by default DefaultSigmaPx(name()); the estimator's noise for points without a covariance.
  double nominal_sigma_px() const { return nominal_sigma_px_; }
  void set_nominal_sigma_px(double sigma_px) { nominal_sigma_px_ = sigma_px; }
  // Whether sigma_px was given (then it overrides the error model).
  bool sigma_override() const { return sigma_override_; }
  void set_sigma_override(bool on) { sigma_override_ = on; }
  const ErrorModel& error_model() const { return model_; }
  void set_error_model(const ErrorModel& m) { model_ = m; }

 protected:
  double frame_noise_dn() const { return frame_noise_dn_; }

 private:
  double nominal_sigma_px_ = 1.0;
  bool sigma_override_ = false;
  ErrorModel model_;
  double frame_noise_dn_ = 0;
};

// The detector whose Detect gives the points `d` starts from, and a key that is equal for two
// detectors exactly when that detection is the same (its name and every resolved option): a base
// detector is its own; a stage over a base, that base; "" (nothing to share) for a stage over a
// stage. Chains with equal keys can share one detection per frame (sim/pipeline/sweep.cc).
std::string SharedBaseKey(Detector& d);
Detector* SharedBase(Detector& d);

// The default `sigma_px` of a registered name, from a table by name (measured on the paper scene;
// README, "Integrity"); a name not in it falls back to the name without its last "+stage" suffix
// (e.g. "harris+fit" to "harris"), then to 1 px.
double DefaultSigmaPx(const std::string& name);

// The error model's keys and values (model_floor_px, ...), for printing a resolved detector.
DetectorParams ErrorModelParams(const ErrorModel& m);

// All registered names, including the +subpix and +fit variants.
std::vector<std::string> DetectorNames();

// The documentation tables of every base detector's keys and of the +subpix and +fit stages
// (key | default | range | meaning, Markdown), from their declarations (util/options.h).
std::string DetectorOptionsMarkdown();

// Creates a registered detector; params override its defaults. On failure returns nullptr, sets
// *error to "expected ..., got ..." text and *bad_key to the offending parameter key (empty when
// the name itself is unknown; then *error lists the known names). Unknown parameter keys are
// errors; `sigma_px` (> 0) and the error model's `model_floor_px`, `model_size_gain`,
// `model_noise_gain`, `model_fit_scale`, `model_fit_floor_px` (each >= 0; defaults
// DefaultErrorModel(name)) are every detector's. error and bad_key may be null.
std::unique_ptr<Detector> CreateDetector(const std::string& name, const DetectorParams& params,
                                         std::string* error, std::string* bad_key);

}  // namespace mvrp
