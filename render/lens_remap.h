// Lens distortion as an image warp. The renderer draws a pinhole image large enough to hold every
// ray of the distorted output image and resamples it: for each output pixel centre, the map gives
// where its ray lands in that pinhole image (OpenCV pixel convention, top row first). sim/ builds
// the map from the imaging model (estimator/imaging_model.h, NormalizedFromPixel); the renderer
// never sees the lens model.
#pragma once

#include <opencv2/core.hpp>

namespace mvrp {

struct LensRemap {
  int width = 0, height = 0;  // the output image
  cv::Mat map_x, map_y;       // CV_32FC1, height x width: pinhole-image pixel of each output pixel
  bool empty() const { return width == 0; }
};

// dst (output size) = src resampled through the map, bilinear in linear radiance (or nearest, for
// depth); pixels whose ray falls outside src are 0.
void ApplyLensRemap(const LensRemap& remap, const cv::Mat& src, bool nearest, cv::Mat* dst);

}  // namespace mvrp
