#include "sim/report/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "util/format.h"

namespace mvrp {
namespace {

cv::Point Pixel(const Eigen::Vector2d& uv) {
  return {static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y()))};
}

bool Drawable(const Eigen::Vector2d& uv) {
  return std::isfinite(uv.x()) && std::isfinite(uv.y()) && std::abs(uv.x()) < 1e6 &&
         std::abs(uv.y()) < 1e6;
}

}  // namespace

std::vector<std::string> OverlayText(const OverlayCaption& caption, const Pose& truth,
                                     const std::vector<BeaconTruth>& beacons,
                                     const ChainFrame& frame) {
  int visible = 0;
  for (const auto& b : beacons) visible += b.visible;
  const std::string line1 =
      Format("frame %d/%d  %s  %s  visible %d  points %zu  pairs %zu  rejected %zu%s%s",
             caption.frame, caption.last_frame, caption.detector.c_str(),
             ToString(frame.mvrp.status), visible, frame.extracted.size(), frame.mvrp.pairs.size(),
             frame.mvrp.rejected.size(), caption.note.empty() ? "" : "  ", caption.note.c_str());
  Eigen::Matrix<double, 6, 1> e = PoseDifference(frame.mvrp.pose, truth);
  for (int i = 0; i < 6; ++i) e[i] = std::round(e[i] * 1e3) / 1e3 + 0.0;  // no "-0.000"
  // The protection levels (estimator/integrity.h), "-" without a covariance.
  const IntegrityResult& in = frame.mvrp.integrity;
  const std::string pl = in.has_covariance
                             ? Format("PL %.2f m %.2f deg%s", in.pl_pos_m, in.pl_att_deg,
                                      in.excluded.empty() ? "" : "  excluded")
                             : std::string("PL -");
  const std::string line2 =
      Format("error x %+.3f y %+.3f z %+.3f m  psi %+.2f theta %+.2f phi %+.2f deg  %s", e[0], e[1],
             e[2], e[3], e[4], e[5], pl.c_str());
  return {line1, line2};
}

void DrawOverlays(const std::vector<BeaconTruth>& beacons, const ChainFrame& frame,
                  const std::vector<std::string>& text, const OverlayStyle& style, cv::Mat* bgr) {
  cv::Mat& img = *bgr;
  auto point_ok = [&](int i) { return i >= 0 && i < static_cast<int>(frame.extracted.size()); };
  auto beacon_ok = [&](int i) { return i >= 0 && i < static_cast<int>(beacons.size()); };
  // Back to front: pair lines, truth rings, extracted dots, rejected crosses.
  for (const auto& m : frame.mvrp.pairs)
    if (beacon_ok(m.beacon) && point_ok(m.point) && Drawable(beacons[m.beacon].uv))
      cv::line(img, Pixel(beacons[m.beacon].uv), Pixel(frame.extracted[m.point]), style.matched, 1,
               cv::LINE_8);
  for (const auto& b : beacons)
    if (b.visible && Drawable(b.uv))
      cv::circle(img, Pixel(b.uv), style.ring_radius_px, style.truth, style.ring_thickness_px,
                 cv::LINE_8);
  for (const auto& p : frame.extracted)
    if (Drawable(p))
      cv::circle(img, Pixel(p), style.dot_radius_px, style.extracted, cv::FILLED, cv::LINE_8);
  const int h = style.cross_half_px;
  for (const auto& m : frame.mvrp.rejected) {
    if (!point_ok(m.point) || !Drawable(frame.extracted[m.point])) continue;
    const cv::Point c = Pixel(frame.extracted[m.point]);
    cv::line(img, c + cv::Point(-h, -h), c + cv::Point(h, h), style.rejected, 2, cv::LINE_8);
    cv::line(img, c + cv::Point(-h, h), c + cv::Point(h, -h), style.rejected, 2, cv::LINE_8);
  }

  // The text bar: the lines share one font scale, the largest (up to 0.45) at which all fit.
  if (text.empty() || style.bar_height_px <= 0) return;
  const int bar = std::min(style.bar_height_px, img.rows);
  cv::rectangle(img, cv::Rect(0, 0, img.cols, bar), style.bar, cv::FILLED);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const int n = static_cast<int>(text.size());
  const double line_h = static_cast<double>(bar) / n;
  double scale = 0.45;
  for (const auto& t : text) {
    int base = 0;
    const cv::Size s = cv::getTextSize(t, font, 1.0, 1, &base);
    if (s.width > 0) scale = std::min(scale, (img.cols - 8.0) / s.width);
    scale = std::min(scale, 0.75 * line_h / std::max(1, s.height + base));
  }
  for (int i = 0; i < n; ++i) {
    int base = 0;
    const cv::Size s = cv::getTextSize(text[i], font, scale, 1, &base);
    const int y = static_cast<int>(line_h * i + 0.5 * (line_h + s.height));
    cv::putText(img, text[i], cv::Point(4, y), font, scale, style.text, 1, cv::LINE_AA);
  }
}

}  // namespace mvrp
