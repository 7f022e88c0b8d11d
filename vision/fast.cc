#include "vision/fast.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include <opencv2/core/hal/intrin.hpp>

#include "vision/nms.h"
#include "vision/params.h"

namespace mvrp {

std::string FastOptions::Check() const { return CheckFields(*this); }

const std::array<cv::Point, 16>& FastCircle() {
  static const std::array<cv::Point, 16> circle = {
      cv::Point(0, -3), cv::Point(1, -3),  cv::Point(2, -2),  cv::Point(3, -1),
      cv::Point(3, 0),  cv::Point(3, 1),   cv::Point(2, 2),   cv::Point(1, 3),
      cv::Point(0, 3),  cv::Point(-1, 3),  cv::Point(-2, 2),  cv::Point(-3, 1),
      cv::Point(-3, 0), cv::Point(-3, -1), cv::Point(-2, -2), cv::Point(-1, -3)};
  return circle;
}

namespace {

// True when the circular 16-bit mask has a run of at least `arc` set bits.
inline bool HasArc(unsigned mask, int arc) {
  unsigned m = mask | (mask << 16);
  unsigned run = m;
  for (int i = 1; i < arc; ++i) run &= m >> i;
  return (run & 0xFFFFu) != 0;
}

// max over arcs of min over the arc of d[i]; d has 16 + arc − 1 entries (wrapped).
inline int BestArcMin(const int* d, int arc) {
  int best = -1000;
  for (int s = 0; s < 16; ++s) {
    int m = d[s];
    for (int i = 1; i < arc && m > best; ++i) m = std::min(m, d[s + i]);
    best = std::max(best, m);
  }
  return best;
}

}  // namespace

void FastSegmentTest(const cv::Mat& v, int threshold, int arc, int border,
                     std::vector<cv::Point>* corners, std::vector<float>* scores,
                     FastBuffers* buffers) {
  CV_Assert(v.type() == CV_8UC1 && border >= 3 && arc >= 9 && arc <= 16);
  const int rows = v.rows, cols = v.cols;
  if (rows <= 2 * border || cols <= 2 * border) return;
  const ptrdiff_t step = static_cast<ptrdiff_t>(v.step);
  ptrdiff_t offsets[16];
  for (int i = 0; i < 16; ++i) offsets[i] = FastCircle()[i].y * step + FastCircle()[i].x;
  const uchar eps = static_cast<uchar>(threshold);
  const uchar need = static_cast<uchar>(arc / 4);  // compass pixels any arc must contain
  std::vector<uchar>& flags = buffers->flags;
  flags.assign(static_cast<size_t>(cols) + 16, uchar{0});
  const int x0 = border, x1 = cols - border;

  // Full segment test and score at p (a compass-test survivor).
  auto full_test = [&](const uchar* p, int x, int y) {
    const int i0 = p[0];
    unsigned bright = 0, dark = 0;
    int d[32];
    for (int i = 0; i < 16; ++i) {
      const int diff = p[offsets[i]] - i0;
      d[i] = diff;
      bright |= static_cast<unsigned>(diff > threshold) << i;
      dark |= static_cast<unsigned>(-diff > threshold) << i;
    }
    const bool is_bright = HasArc(bright, arc), is_dark = HasArc(dark, arc);
    if (!is_bright && !is_dark) return;
    corners->emplace_back(x, y);
    if (!scores) return;
    for (int i = 16; i < 16 + arc - 1; ++i) d[i] = d[i - 16];
    int best = is_bright ? BestArcMin(d, arc) : -1000;
    if (is_dark) {
      int neg[32];
      for (int i = 0; i < 16 + arc - 1; ++i) neg[i] = -d[i];
      best = std::max(best, BestArcMin(neg, arc));
    }
    scores->push_back(static_cast<float>(best - 1));
  };

  for (int y = border; y < rows - border; ++y) {
    const uchar* c = v.ptr<uchar>(y);
    const uchar* up = c - 3 * step;
    const uchar* down = c + 3 * step;
    uchar* f = flags.data();
    int x = x0;
#if CV_SIMD128
    // Compass test on 16 pixels at once. With s1 <= s2 <= s3 <= s4 the sorted compass values,
    // at least `need` are brighter than p + ε iff s(5 − need) > p + ε, and at least `need` are
    // darker than p − ε iff s(need) < p − ε; saturating arithmetic (+, − on v_uint8x16) gives
    // min(255, p + ε), max(0, p − ε) and the "greater" test as a non-zero difference. Most blocks
    // have no survivor and are skipped whole.
    auto simd_row = [&](auto need_constant) {
      constexpr int kNeed = decltype(need_constant)::value;
      const cv::v_uint8x16 veps = cv::v_setall_u8(eps), zero = cv::v_setzero_u8();
      // Blocks of 16; the last block overlaps the previous one instead of a scalar tail, its
      // lanes already tested are skipped.
      for (int first = x; x < x1; x += 16) {
        int skip = 0;
        if (x + 16 > x1) {
          if (x1 - 16 < first) break;  // narrower than one block: scalar loop below
          skip = x - (x1 - 16);
          x = x1 - 16;
        }
        const cv::v_uint8x16 p = cv::v_load(c + x);
        const cv::v_uint8x16 a = cv::v_load(up + x), r = cv::v_load(c + x + 3);
        const cv::v_uint8x16 b = cv::v_load(down + x), l = cv::v_load(c + x - 3);
        const cv::v_uint8x16 min_ar = cv::v_min(a, r), max_ar = cv::v_max(a, r);
        const cv::v_uint8x16 min_bl = cv::v_min(b, l), max_bl = cv::v_max(b, l);
        const cv::v_uint8x16 mid_lo = cv::v_max(min_ar, min_bl), mid_hi = cv::v_min(max_ar, max_bl);
        const cv::v_uint8x16 s1 = cv::v_min(min_ar, min_bl), s4 = cv::v_max(max_ar, max_bl);
        const cv::v_uint8x16 s2 = cv::v_min(mid_lo, mid_hi), s3 = cv::v_max(mid_lo, mid_hi);
        const cv::v_uint8x16 bright_s = kNeed == 2 ? s3 : kNeed == 3 ? s2 : s1;
        const cv::v_uint8x16 dark_s = kNeed == 2 ? s2 : kNeed == 3 ? s3 : s4;
        const cv::v_uint8x16 over = (bright_s - (p + veps)) | ((p - veps) - dark_s);
        const cv::v_uint8x16 pass = over != zero;
        if (!cv::v_check_any(pass)) continue;
        cv::v_store(f, pass);
        for (int i = skip; i < 16; ++i)
          if (f[i]) full_test(c + x + i, x + i, y);
      }
    };
    if (need == 2)
      simd_row(std::integral_constant<int, 2>());
    else if (need == 3)
      simd_row(std::integral_constant<int, 3>());
    else
      simd_row(std::integral_constant<int, 4>());
#endif
    for (; x < x1; ++x) {
      const int p = c[x];
      const int hi = std::min(255, p + threshold), lo = std::max(0, p - threshold);
      const int a = up[x], r = c[x + 3], b = down[x], l = c[x - 3];
      const int nb = (a > hi) + (r > hi) + (b > hi) + (l > hi);
      const int nd = (a < lo) + (r < lo) + (b < lo) + (l < lo);
      if (nb >= need || nd >= need) full_test(c + x, x, y);
    }
  }
}

FastDetector::FastDetector(const FastOptions& options, std::string name)
    : options_(options), name_(std::move(name)) {}

DetectorParams FastDetector::Params() const { return ToParams(options_); }

void FastDetector::Detect(const cv::Mat& v, std::vector<FeaturePoint>* out) {
  CV_Assert(v.type() == CV_8UC1);
  out->clear();
  if (response_.rows != v.rows || response_.cols != v.cols) {
    response_ = cv::Mat::zeros(v.rows, v.cols, CV_32FC1);
  } else {
    for (const cv::Point& p : candidates_) response_.at<float>(p.y, p.x) = 0;
  }
  candidates_.clear();
  scores_.clear();
  FastSegmentTest(v, options_.threshold, options_.arc, options_.border, &candidates_, &scores_,
                  &buffers_);
  for (size_t i = 0; i < candidates_.size(); ++i)
    response_.at<float>(candidates_[i].y, candidates_[i].x) = scores_[i];
  SuppressNonMaxima(response_, candidates_, options_.nms_radius, out);
  KeepStrongest(options_.max_points, out);
}

}  // namespace mvrp
