// Per-point uncertainty: every extracted point carries a 2x2 covariance (px²) from what its own
// image shows, for the estimator's weighted fit, residual test and protection levels
// (estimator/integrity.h).
//
// Noise from the image (ImageNoiseDn). The frame's per-pixel noise sigma in DN, from the frame
// itself: the response of Immerkær's mask
//     N = [1 -2 1; -2 4 -2; 1 -2 1]
// (zero on any locally planar brightness, so shading and smooth gradients drop out; its response
// to i.i.d. noise of sigma has standard deviation 6 sigma) on every second pixel of every second
// row whose 3x3 neighbourhood is neither clipped at 0 nor saturated, and the robust scale of those
// responses, 1.4826 median|N * V| / 6 (edges, texture and lights are the few large responses the
// median ignores). Floored at 1/sqrt(12) DN, the 8-bit quantisation.
//
// The light at a point (MeasureLight): in the 17x17 window around it, the background (median of the
// window's perimeter), the peak (largest value within 2 px), contrast = peak - background, the
// apparent radius r = sqrt(n / pi) of the n pixels at or above background + contrast / 2, and the
// saturated pixels (>= 255).
//
// Error models (ErrorModel), one per detector name, each parameter a detector option (`model_*`
// keys, vision/detector.h) so that a scene or a calibration file (`error_models:`) sets them:
//   a base detector's point (a corner or a segment-test point on the rim of a light, or a fit
//   that was rejected):   sigma² = floor² + (size_gain r)² +
//                                  (noise_gain sigma_n max(r, 1) / max(contrast, 1))²
//                         per axis, isotropic (r, contrast from MeasureLight, sigma_n the frame's);
//   a point the +fit stage refined: C = ((1 - x) + fit_scale² x) C_fit + fit_floor² I, with
//                         C_fit the fit's own covariance (vision/beacon_fit.h: the inverse normal
//                         matrix at the solution scaled by the larger of the residual variance and
//                         sigma_n²), x the share of that scale beyond the frame's noise (model
//                         error, which is correlated over the window and so worth more than white
//                         noise: fit_scale), and fit_floor the model error the residuals do not
//                         show;
//                         A base detector's points (not a +fit stage's rejected fits) keep at
//                         least the name's DefaultSigmaPx (vision/detector.h: the single value
//                         the integrity was calibrated with before, which covers the rim biases
//                         of bloomed and saturated lights the model's radius does not see);
//   either, when the light's contrast is under 3 sigma_n (not a light the image shows): at least
//                         2 px per axis.
// A detector given `sigma_px` ignores its model: every point gets sigma_px² I (the override).
// The defaults by name come from the calibration campaign scenes/campaigns/calibration.yaml
// (scripts/calibrate.py; docs/estimator.md, "Uncertainty").
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace mvrp {

struct FeaturePoint;

// The frame's per-pixel noise, DN (see above). v: CV_8UC1.
double ImageNoiseDn(const cv::Mat& v);

struct LightMeasure {
  double background = 0, peak = 0, contrast = 0;  // DN
  double radius_px = 0;                           // apparent radius
  int saturated = 0;                              // pixels >= 255 in the window
};
LightMeasure MeasureLight(const cv::Mat& v, cv::Point2f pt);

struct ErrorModel {
  double floor_px = 0.5;
  double size_gain = 0.3;
  double noise_gain = 1.0;
  double fit_scale = 1.0;
  double fit_floor_px = 0.02;
};

// The entry of a per-name table (entries with a `name` member) for a detector name: the name
// itself, else the name without its last "+stage", and so on; null when none matches.
template <class Entry, size_t N>
const Entry* FindByName(const Entry (&table)[N], std::string name) {
  for (;;) {
    for (const Entry& e : table)
      if (name == e.name) return &e;
    const size_t plus = name.rfind('+');
    if (plus == std::string::npos || plus == 0) return nullptr;
    name.resize(plus);
  }
}

// The calibrated model of a registered name (a name not in the table falls back as
// DefaultSigmaPx does: without its last "+stage", then a generic model).
ErrorModel DefaultErrorModel(const std::string& name);

// Fills every point's covariance from the model: refined points (fit_uu > 0) from their fit, the
// others from MeasureLight on v; noise_dn is the frame's (ImageNoiseDn).
// base_floor_px: the least per-axis sigma of points that were not refined (0: none).
void AssignCovariances(const cv::Mat& v, double noise_dn, const ErrorModel& model,
                       std::vector<FeaturePoint>* points, double base_floor_px = 0);

}  // namespace mvrp
