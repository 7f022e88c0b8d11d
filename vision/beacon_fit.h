// Sub-pixel position of a beacon light by fitting a model of its image (not in the paper;
// registered as `<name>+fit` for every base detector, vision/detector.h). `+subpix`
// (vision/subpixel.h) is the cheap centroid; this stage models the local background as well, so a
// light beside a hull brightness step, with a saturated core, is not pulled toward the bright side.
//
// Model, over the (2·radius+1)² window around the detection (x, y relative to its centre):
//   V̂(x, y) = B(x, y) + A · L(x, y),
//   L = ½·erfc((d − R) / (√2·s)),  d = |(x, y) − (u0, v0)|   a disc of radius R blurred by a
//                                                          Gaussian PSF of σ = s (the light),
//   B = b0 + bu·x + bv·y + h·Φ((cos φ·x + sin φ·y − c) / w)  a plane plus a straight blurred step
//                                                          (Φ the normal CDF), the hull or sky.
// Pixels at or above `saturation` are censored: they only say V̂ >= saturation, so their residual
// is min(0, V̂ − saturation); the others give V̂ − V. The residuals are weighted by Cauchy's
// robust loss of scale robust_scale (a second edge or a corner of the hull in the window is
// down-weighted, not fitted) and minimised by Levenberg–Marquardt (12 parameters, or 8 without
// the step) from a start taken from the data: the light from the centroid of its brightest pixels
// (the window re-centred on it once when it sits more than 1.5 px off), the step from the best
// split into a dark and a bright side of the pixels away from the light, along 8 orientations (no
// step when the best split differs by less than min_step DN). The model is the renderer's light
// (render/renderer.h) with its parameters free; the detector knows nothing of the render settings.
//
// A detection is a light, and refined, when: the window lies inside the image; its peak exceeds
// the perimeter's 90th percentile by min_contrast DN (a hull corner, an edge or the sky has no such
// peak; this test is cheap and runs first); the fit ends (after at most max_iterations, or when the
// centre moves less than 0.005 px) with a finite result, A > 0 and 0 <= R < radius; the light lies
// at most max_shift px from the detection; and the RMS residual over the light's pixels (those
// where A·L >= 5 DN) is at most max_rms DN. Otherwise the detection
// is rejected: kept as it is, or removed when drop_rejected is 1.
//
// Defaults and why (the 71 paper frames against truth.csv): radius 5 holds the largest paper
// beacon (R ≈ 2.8 px plus its blur) with a ring of background; 6 gives the same error (0.009 px
// per axis) for 40 % more time. max_shift 5: FAST and SUSAN fire on the rim of the largest lights,
// up to ~4 px off centre (3 leaves σ at 0.39 px for susan+fit, 0.24 for fast+fit). max_rms 20: the
// paper's beacons reach 17 DN where the light lies over the sky (V = max(R, G, B) is not additive
// there). Keeping the rejected detections (drop_rejected 0) changed no pose against dropping them
// and never loses a beacon the base detector found.
#pragma once

#include "util/options.h"

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/detector.h"

namespace mvrp {

struct BeaconFitOptions {
  int radius = 5;              // window half-size, px (the light and a ring of background)
  int max_iterations = 10;     // Levenberg–Marquardt iterations
  double saturation = 255;     // DN at and above which a pixel is censored
  double min_contrast = 20;    // DN the peak must exceed the perimeter's 90th percentile by
  double min_step = 15;        // DN between the two sides of the best split to fit a step
  double robust_scale = 10;    // DN, Cauchy loss scale
  double max_shift = 5;        // px from the detection
  double max_rms = 20;         // DN, RMS residual over the light's pixels
  bool drop_rejected = false;  // remove rejected detections instead of keeping them unrefined

  std::string Check() const;
  template <class V>
  void Visit(V&& v) {
    v("radius", radius, Closed(3, 12), "window half-size, px (the light and a ring of background)");
    v("max_iterations", max_iterations, Closed(1, 100), "Levenberg-Marquardt iterations");
    v("saturation", saturation, Closed(1, 255), "DN at and above which a pixel is censored");
    v("min_contrast", min_contrast, Closed(0, 255),
      "DN the peak must exceed the perimeter's 90th percentile by");
    v("min_step", min_step, Closed(0, 255),
      "DN between the two sides of the best split to fit a step");
    v("robust_scale", robust_scale, OpenLow(0, 1000), "DN, Cauchy loss scale");
    v("max_shift", max_shift, Closed(0, 100), "px from the detection");
    v("max_rms", max_rms, OpenLow(0, 1000), "DN, RMS residual over the light's pixels");
    v("drop_rejected", drop_rejected, AnyValue(),
      "remove rejected detections instead of keeping them unrefined");
  }
};

// Why a fit ended (for tests and diagnostics).
enum class BeaconFitStatus {
  kRefined,
  kOutsideImage,
  kNoPeak,
  kNotConverged,
  kBadLight,  // A <= 0 or R outside [0, radius]
  kMovedTooFar,
  kPoorFit,
};

struct BeaconFitResult {
  BeaconFitStatus status = BeaconFitStatus::kNoPeak;
  cv::Point2d centre;  // image coordinates; the detection when not refined
  double amplitude = 0, disc_radius = 0, psf_sigma = 0;
  bool step = false;  // the background model had a step
  double rms = 0;     // DN over the light's pixels
  int iterations = 0;
  // The centre's covariance (uu, uv, vv), px², when refined: the (u0, v0) block of the inverse
  // robust-weighted normal matrix at the solution, times the larger of the weighted residual
  // variance (sum w r² / (n - parameters)) and noise_dn². A refined fit whose normal matrix is
  // singular there is not refined (kNotConverged).
  double cov[3] = {0, 0, 0};
  // The share of cov's scale that the residuals show beyond noise_dn (model error: 0 when the
  // frame's noise explains the residuals).
  double excess = 0;
};

// Fits the model around `start` (image coordinates). v: CV_8UC1. noise_dn: the frame's pixel
// noise (vision/point_uncertainty.h ImageNoiseDn), a floor under the residual's for cov.
BeaconFitResult FitBeacon(const cv::Mat& v, cv::Point2f start, const BeaconFitOptions& options,
                          double noise_dn = 0);

// Refines every point of *points in place (responses unchanged; fit_uu, fit_uv, fit_vv the fit's
// cov); rejected points are kept or, with drop_rejected, removed (the order of the others is
// kept).
void RefineBeaconFit(const cv::Mat& v, const BeaconFitOptions& options,
                     std::vector<FeaturePoint>* points, double noise_dn = 0);

// A base detector followed by RefineBeaconFit. Its parameters are the base's plus the fit options
// with the prefix "fit_" (fit_radius, fit_max_iterations, ...).
class BeaconFitDetector : public Detector {
 public:
  BeaconFitDetector(std::unique_ptr<Detector> base, const BeaconFitOptions& options);
  const std::string& name() const override { return name_; }
  void Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) override;
  DetectorParams Params() const override;
  Detector* base() override { return base_.get(); }
  void Refine(const cv::Mat& v, std::vector<FeaturePoint>* points) override;

 private:
  std::unique_ptr<Detector> base_;
  BeaconFitOptions options_;
  std::string name_;
};

}  // namespace mvrp
