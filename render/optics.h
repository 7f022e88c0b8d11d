// Optics and sensor impairments on the linear image (CV_32FC3, RGB, top row first), each a small
// stage with its own options (render/render_options.h). Deterministic: no randomness.
//
// Glare (AddGlare): the lens scatters sunlight over the image. With theta the angle between a
// pixel's ray and the sun, the veil adds veil * h^2 / (theta^2 + h^2) (a Lorentzian in angle of
// half width h = halo_deg, after the glare spread functions of Stiles-Holladay and Vos: most of the
// light near the sun, a long tail). When the sun is in front of the camera its disc (0.267 deg
// radius) is added at sun_radiance, and lens-flare ghosts (reflections between lens surfaces)
// appear as soft discs on the line from the sun's image s through the principal point c, at
// c + g (s - c) for the gains g of kGhosts, with radiance `flare` times a tint, fading as the sun
// leaves the field (a ghost needs the sun's light to enter the lens).
//
// Vignetting (ApplyVignetting): natural illumination falloff cos^4(theta) of the field angle,
// weighted by `strength` (1 - s + s cos^4).
//
// Blooming (Bloom): a pixel holds full_well charge (after the sensor gain); the fraction `spill`
// of the excess leaves it and spreads over its neighbours with a Gaussian of sigma_px across and
// streak_px along the columns (charge runs along a CCD column). Charge is conserved (away from the
// border): the spilled excess is redistributed, not lost.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "render/render_options.h"

namespace mvrp {

struct PinholeView {
  double fx = 0, fy = 0, cx = 0, cy = 0;  // OpenCV pixel convention
};

// `depth` (CV_32FC1, 0 where the sky is seen): the sun behind the mesh (its image's pixel has a
// depth) makes no glare.
void AddGlare(const GlareOptions& o, const PinholeView& k, const Eigen::Vector3d& sun_camera,
              const cv::Mat& depth, cv::Mat* linear);

// *map: CV_32FC1 factor per pixel, rebuilt only when the size or view changes.
void ApplyVignetting(const VignettingOptions& o, const PinholeView& k, cv::Mat* map,
                     cv::Mat* linear);

// `gain`: the sensor's total gain (charge = gain * radiance). *scratch is reused.
void Bloom(const BloomOptions& o, double gain, cv::Mat* linear, cv::Mat* scratch);

}  // namespace mvrp
