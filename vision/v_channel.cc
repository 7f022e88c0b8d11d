#include "vision/v_channel.h"

#include <algorithm>
#include <stdexcept>

namespace mvrp {

void VChannel(const cv::Mat& rgb, cv::Mat* out) {
  if (rgb.type() == CV_8UC1) {
    *out = rgb;
    return;
  }
  if (rgb.type() != CV_8UC3) throw std::invalid_argument("VChannel: expected an 8-bit RGB image");
  out->create(rgb.rows, rgb.cols, CV_8UC1);
  for (int r = 0; r < rgb.rows; ++r) {
    const uchar* s = rgb.ptr<uchar>(r);
    uchar* d = out->ptr<uchar>(r);
    for (int c = 0; c < rgb.cols; ++c, s += 3) d[c] = std::max(s[0], std::max(s[1], s[2]));
  }
}

cv::Mat VChannel(const cv::Mat& rgb) {
  cv::Mat v;
  VChannel(rgb, &v);
  return v;
}

}  // namespace mvrp
