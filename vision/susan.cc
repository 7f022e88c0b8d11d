#include "vision/susan.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/nms.h"
#include "vision/params.h"

namespace mvrp {
namespace {
constexpr double kOne = 1 << 20;  // fixed-point scale of the comparison table
}  // namespace

std::string SusanOptions::Check() const { return CheckFields(*this); }

const std::array<cv::Point, 37>& SusanMask() {
  static const std::array<cv::Point, 37> mask = [] {
    std::array<cv::Point, 37> m;
    int i = 0;
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx)
        if (dx * dx + dy * dy <= 10) m[i++] = cv::Point(dx, dy);  // widths 3,5,7,7,7,5,3
    return m;
  }();
  return mask;
}

double SusanUsanArea(const cv::Mat& v, int x, int y, double t) {
  const double i0 = v.at<uchar>(y, x);
  double n = 0;
  for (const cv::Point& d : SusanMask())
    n += std::exp(-std::pow((v.at<uchar>(y + d.y, x + d.x) - i0) / t, 6));
  return n;
}

bool SusanFalseCornerTests(const std::array<float, 49>& c) {
  auto at = [&](int dx, int dy) { return static_cast<double>(c[(dy + 3) * 7 + dx + 3]); };
  double n = 0, mx = 0, my = 0;
  for (const cv::Point& d : SusanMask()) {
    const double s = at(d.x, d.y);
    n += s, mx += s * d.x, my += s * d.y;
  }
  // Centroid: |m/n|² > ½.
  if (!(2 * (mx * mx + my * my) > n * n)) return false;
  // Contiguity along the dominant axis of m (x only where |m_y| < |m_x|); m ≠ 0 here. The slope
  // and its multiples are single precision, as in Smith's program, so that halves round alike.
  const bool along_x = std::abs(my) < std::abs(mx);
  const double major = along_x ? mx : my, minor = along_x ? my : mx;
  const int sign = major > 0 ? 1 : -1;
  const float slope = static_cast<float>(minor) / static_cast<float>(std::abs(major));
  double sum = 0;
  for (int k = 1; k <= 3; ++k) {
    const int a = k * sign;
    const int b = static_cast<int>(std::lround(static_cast<float>(k) * slope));  // half: away
    sum += along_x ? at(a, b) : at(b, a);
  }
  return sum > 2.9;
}

SusanDetector::SusanDetector(const SusanOptions& options, std::string name)
    : options_(options), name_(std::move(name)) {
  kernel7_ = cv::Mat::ones(7, 7, CV_8UC1);
  for (int d = -255; d <= 255; ++d)
    lut_[d + 255] = static_cast<float>(std::exp(-std::pow(d / options_.t, 6)));
  for (int i = 0; i < 511; ++i) lut_fixed_[i] = static_cast<int32_t>(std::lround(lut_[i] * kOne));
  // Early rejection (1): every mask pixel within D of the nucleus proves n >= 1 + 36·c(D) >= g.
  // The margin covers the rounding of the fixed-point table (at most 37 · 2^-21).
  auto largest_diff = [&](double need) {
    int d = -1;
    while (d < 255 && lut_[255 + d + 1] >= need) ++d;
    return d;
  };
  similar_max_diff_ = largest_diff((options_.g - 1 + 1e-4) / 36);
  // (2): q0 mask pixels within D' of the nucleus prove n >= 1 + q0·c(D') >= g.
  reject_count_ = static_cast<int>(std::floor(options_.g - 1)) + 1;
  count_max_diff_ =
      reject_count_ <= 36 ? largest_diff((options_.g - 1 + 1e-4) / reject_count_) : -1;
}

DetectorParams SusanDetector::Params() const { return ToParams(options_); }

bool SusanDetector::PassesFalseCornerTests(const uchar* nucleus) const {
  std::array<float, 49> c;
  const int i0 = nucleus[0];
  const ptrdiff_t step = static_cast<ptrdiff_t>(step_);
  for (int dy = -3, k = 0; dy <= 3; ++dy)
    for (int dx = -3; dx <= 3; ++dx) c[k++] = lut_[nucleus[dy * step + dx] - i0 + 255];
  return SusanFalseCornerTests(c);
}

void SusanDetector::Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) {
  CV_Assert(v.type() == CV_8UC1);
  out->clear();
  const int rows = v.rows, cols = v.cols, b = options_.border;
  if (response_.rows != rows || response_.cols != cols) {
    response_ = cv::Mat::zeros(rows, cols, CV_32FC1);
  } else {
    for (const cv::Point& p : candidates_) response_.at<float>(p.y, p.x) = 0;
  }
  candidates_.clear();
  if (rows <= 2 * b || cols <= 2 * b) return;
  if (step_ != v.step) {
    step_ = v.step;
    int i = 0;
    for (const cv::Point& d : SusanMask())
      if (d != cv::Point(0, 0)) offsets_[i++] = d.y * static_cast<int>(step_) + d.x;
  }
  const int dmax = similar_max_diff_;
  const float g = static_cast<float>(options_.g);
  const float min_response = static_cast<float>(options_.min_response);
  const int32_t* lut = lut_fixed_.data() + 255;
  const int32_t g_fixed = static_cast<int32_t>(std::ceil(options_.g * kOne));

  // Exact n(r0), stopping once the partial sum reaches g (the mask is summed row by row).
  auto exact = [&](const uchar* p, int x, int y) {
    const int i0 = p[0];
    int32_t sum = static_cast<int32_t>(kOne);  // the nucleus itself
    static constexpr int kRowEnds[] = {3, 8, 15, 21, 28, 33, 36};
    int k = 0;
    for (int end : kRowEnds) {
      for (; k < end; ++k) sum += lut[p[offsets_[k]] - i0];
      if (sum >= g_fixed) return;
    }
    const float n = static_cast<float>(sum / kOne);
    if (n >= g) return;
    const float r = g - n;
    if (r <= min_response) return;
    if (options_.false_corner_tests && !PassesFalseCornerTests(p)) return;
    response_.at<float>(y, x) = r;
    candidates_.emplace_back(x, y);
  };

  if (dmax < 0) {  // no rejection possible: every pixel gets the exact sum
    for (int y = b; y < rows - b; ++y)
      for (int x = b; x < cols - b; ++x) exact(v.ptr<uchar>(y) + x, x, y);
  } else {
    // Max and min over each pixel's 7×7 neighbourhood (OpenCV's separable, vectorised filters).
    cv::dilate(v, max7_, kernel7_, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
    cv::erode(v, min7_, kernel7_, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
    const int xa = b, xb = cols - b;  // columns of nuclei
    const uchar dm = static_cast<uchar>(dmax);
    for (int y = b; y < rows - b; ++y) {
      const uchar* c = v.ptr<uchar>(y);
      const uchar* mx = max7_.ptr<uchar>(y);
      const uchar* mn = min7_.ptr<uchar>(y);
      int x = xa;
#if CV_SIMD128
      const cv::v_uint8x16 vd = cv::v_setall_u8(dm), zero = cv::v_setzero_u8();
      const cv::v_uint8x16 vd2 = cv::v_setall_u8(static_cast<uchar>(std::max(0, count_max_diff_)));
      const cv::v_uint8x16 vq0 = cv::v_setall_u8(static_cast<uchar>(reject_count_));
      alignas(16) uchar flags[16];
      for (; x + 16 <= xb; x += 16) {
        const cv::v_uint8x16 hi = cv::v_load(mx + x), lo = cv::v_load(mn + x);
        const cv::v_uint8x16 p = cv::v_load(c + x);
        // Saturating differences: max − p and p − min.
        const cv::v_uint8x16 cand = ((hi - p) > vd) | ((p - lo) > vd);
        if (!cv::v_check_any(cand)) continue;
        cv::v_uint8x16 keep = cand;
        if (count_max_diff_ >= 0) {
          // Count the mask pixels within D' of each nucleus; q0 or more reject it.
          cv::v_uint8x16 count = zero;
          for (int k = 0; k < 36; ++k) {
            const cv::v_uint8x16 r = cv::v_load(c + x + offsets_[k]);
            const cv::v_uint8x16 d = (r - p) | (p - r);  // |r − p|, saturating
            count = cv::v_sub_wrap(count, (d - vd2) == zero);
          }
          keep = keep & (count < vq0);
          if (!cv::v_check_any(keep)) continue;
        }
        cv::v_store_aligned(flags, keep);
        for (int i = 0; i < 16; ++i)
          if (flags[i]) exact(c + x + i, x + i, y);
      }
#endif
      for (; x < xb; ++x) {
        if (mx[x] - c[x] > dm || c[x] - mn[x] > dm) exact(c + x, x, y);
      }
    }
  }
  SuppressNonMaxima(response_, candidates_, options_.nms_radius, out);
  KeepStrongest(options_.max_points, out);
}

}  // namespace mvrp
