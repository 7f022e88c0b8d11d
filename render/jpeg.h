// JPEG compression of the 8-bit frame (a camera that streams compressed video): the image is
// encoded at `quality` (1..100, libjpeg's scale) and decoded back, in place. Deterministic for a
// given libjpeg. *buf is reused.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace mvrp {

void JpegRoundTrip(int quality, cv::Mat* rgb, std::vector<uchar>* buf);

}  // namespace mvrp
