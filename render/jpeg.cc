#include "render/jpeg.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace mvrp {

void JpegRoundTrip(int quality, cv::Mat* rgb, std::vector<uchar>* buf) {
  cv::Mat bgr;
  cv::cvtColor(*rgb, bgr, cv::COLOR_RGB2BGR);
  cv::imencode(".jpg", bgr, *buf, {cv::IMWRITE_JPEG_QUALITY, quality});
  const cv::Mat decoded = cv::imdecode(*buf, cv::IMREAD_COLOR);
  cv::cvtColor(decoded, *rgb, cv::COLOR_BGR2RGB);
}

}  // namespace mvrp
