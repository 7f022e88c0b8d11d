// The V channel of HSV (§3): V = max(R, G, B), the image every detector works on.
#pragma once

#include <opencv2/core.hpp>

namespace mvrp {

// rgb: CV_8UC3 in R, G, B order (the renderer's output) or CV_8UC1 (returned as is, shallow).
// out is reused when it already has the right size and type.
void VChannel(const cv::Mat& rgb, cv::Mat* out);
cv::Mat VChannel(const cv::Mat& rgb);

}  // namespace mvrp
