#include "render/lens_remap.h"

#include <opencv2/imgproc.hpp>

namespace mvrp {

void ApplyLensRemap(const LensRemap& remap, const cv::Mat& src, bool nearest, cv::Mat* dst) {
  cv::remap(src, *dst, remap.map_x, remap.map_y, nearest ? cv::INTER_NEAREST : cv::INTER_LINEAR,
            cv::BORDER_CONSTANT, cv::Scalar::all(0));
}

}  // namespace mvrp
