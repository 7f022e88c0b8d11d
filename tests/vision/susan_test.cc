// SUSAN (vision/susan.h): n(r0) on hand-made configurations, the detector (with its vectorised
// early rejections) against a brute-force evaluation of the definition, Smith's false-corner tests
// on hand-made USANs, and the detector with them against Smith's program (susan_corners of SUSAN
// 2l, transcribed below from its definitions).
#include "vision/susan.h"

#include <cstdlib>
#include <random>
#include <tuple>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/vision/synthetic.h"
#include "vision/v_channel.h"

namespace mvrp {
namespace {

TEST(SusanTest, MaskHas37PixelsInRowsOf3577753) {
  const auto& mask = SusanMask();
  int widths[7] = {0};
  for (const cv::Point& p : mask) widths[p.y + 3]++;
  const int expected[7] = {3, 5, 7, 7, 7, 5, 3};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(widths[i], expected[i]) << i;
  EXPECT_EQ(std::count(mask.begin(), mask.end(), cv::Point(0, 0)), 1);
}

TEST(SusanTest, UsanAreaOnHandMadeConfigurations) {
  const double t = 25;
  // Uniform: every pixel assimilates the nucleus, n = 37 (nucleus included).
  const cv::Mat uniform(9, 9, CV_8UC1, cv::Scalar(100));
  EXPECT_NEAR(SusanUsanArea(uniform, 4, 4, t), 37, 1e-9);
  // Half-plane: nucleus on the first bright column, so the columns dx >= 0 assimilate:
  // 7 + 7 + 5 + 3 = 22 >= g (no corner on a straight edge); on the last dark column likewise.
  cv::Mat half(9, 9, CV_8UC1, cv::Scalar(40));
  half.colRange(4, 9).setTo(200);
  EXPECT_NEAR(SusanUsanArea(half, 4, 4, t), 22, 1e-9);
  EXPECT_NEAR(SusanUsanArea(half, 3, 4, t), 22, 1e-9);
  // A 90° corner, nucleus at the corner pixel of the bright quadrant: 4 + 4 + 3 + 2 = 13 < g.
  cv::Mat corner(9, 9, CV_8UC1, cv::Scalar(40));
  corner(cv::Rect(4, 4, 5, 5)).setTo(200);
  EXPECT_NEAR(SusanUsanArea(corner, 4, 4, t), 13, 1e-9);
  // Outside that corner (dark, diagonal neighbour): all but the 6 bright mask pixels
  // (1,1), (1,2), (1,3), (2,1), (2,2), (3,1).
  EXPECT_NEAR(SusanUsanArea(corner, 3, 3, t), 37 - 6, 1e-9);
  // A single bright pixel: its USAN is itself.
  cv::Mat spot(9, 9, CV_8UC1, cv::Scalar(40));
  spot.at<uchar>(4, 4) = 250;
  EXPECT_NEAR(SusanUsanArea(spot, 4, 4, t), 1, 1e-9);
  // c = exp(−(Δ/t)⁶): a difference of exactly t counts e⁻¹.
  cv::Mat step(9, 9, CV_8UC1, cv::Scalar(100));
  step.at<uchar>(1, 4) = 125;
  EXPECT_NEAR(SusanUsanArea(step, 4, 4, t), 36 + std::exp(-1.0), 1e-9);
}

// Brute force: R from SusanUsanArea at every pixel, then the same 5×5 suppression rule.
std::vector<FeaturePoint> BruteForce(const cv::Mat& v, const SusanOptions& o) {
  cv::Mat r = cv::Mat::zeros(v.size(), CV_64FC1);
  for (int y = o.border; y < v.rows - o.border; ++y)
    for (int x = o.border; x < v.cols - o.border; ++x) {
      const double n = SusanUsanArea(v, x, y, o.t);
      if (!(n < o.g && o.g - n > o.min_response)) continue;
      if (o.false_corner_tests) {
        std::array<float, 49> c;
        for (int dy = -3, k = 0; dy <= 3; ++dy)
          for (int dx = -3; dx <= 3; ++dx) {
            const double d = v.at<uchar>(y + dy, x + dx) - v.at<uchar>(y, x);
            c[k++] = static_cast<float>(std::exp(-std::pow(d / o.t, 6)));
          }
        if (!SusanFalseCornerTests(c)) continue;
      }
      r.at<double>(y, x) = o.g - n;
    }
  std::vector<FeaturePoint> out;
  for (int y = 0; y < v.rows; ++y)
    for (int x = 0; x < v.cols; ++x) {
      const double c = r.at<double>(y, x);
      if (c <= 0) continue;
      bool keep = true;
      for (int dy = -o.nms_radius; dy <= o.nms_radius && keep; ++dy)
        for (int dx = -o.nms_radius; dx <= o.nms_radius && keep; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if ((dx == 0 && dy == 0) || xx < 0 || yy < 0 || xx >= v.cols || yy >= v.rows) continue;
          const double q = r.at<double>(yy, xx);
          keep = (dy < 0 || (dy == 0 && dx < 0)) ? c > q : c >= q;
        }
      if (keep) out.push_back({cv::Point2f(x, y), static_cast<float>(c)});
    }
  return out;
}

TEST(SusanTest, DetectorEqualsBruteForceDefinition) {
  std::mt19937 rng(5);
  std::vector<std::pair<double, cv::Mat>> images;  // (t, image)
  for (double t : {25.0, 60.0}) {
    for (int trial = 0; trial < 3; ++trial) {
      // Smooth shading, blocks, spots and noise.
      cv::Mat v(50, 71, CV_8UC1);
      std::uniform_int_distribution<int> level(0, 255), noise(-3, 3);
      cv::Mat blocks(6, 8, CV_8UC1);
      for (int i = 0; i < blocks.rows * blocks.cols; ++i)
        blocks.data[i] = static_cast<uchar>(level(rng));
      cv::resize(blocks, v, v.size(), 0, 0, cv::INTER_NEAREST);
      for (int i = 0; i < 6; ++i)
        testing::AddBlob(&v, 5 + level(rng) % 60, 5 + level(rng) % 40, 0.8 + 0.2 * i, 255);
      for (int y = 0; y < v.rows; ++y)
        for (int x = 0; x < v.cols; ++x)
          v.at<uchar>(y, x) = cv::saturate_cast<uchar>(v.at<uchar>(y, x) + x / 10 + noise(rng));
      images.emplace_back(t, v);
    }
  }
  int total[2] = {0, 0}, changed = 0;
  for (const auto& [t, v] : images) {
    std::vector<FeaturePoint> pts[2];
    for (int tests = 0; tests < 2; ++tests) {
      SusanOptions o;
      o.t = t;
      o.false_corner_tests = tests;
      o.max_points = 100000;
      std::vector<FeaturePoint>& got = pts[tests];
      SusanDetector(o).Detect(v, &got);
      std::vector<FeaturePoint> want = BruteForce(v, o);
      std::sort(got.begin(), got.end(), [](const FeaturePoint& a, const FeaturePoint& b) {
        return a.pt.y != b.pt.y ? a.pt.y < b.pt.y : a.pt.x < b.pt.x;
      });
      ASSERT_EQ(got.size(), want.size()) << "t " << t << " tests " << tests;
      for (size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].pt, want[i].pt);
        EXPECT_NEAR(got[i].response, want[i].response, 1e-4);
      }
      total[tests] += static_cast<int>(got.size());
    }
    changed +=
        pts[0].size() != pts[1].size() ||
        !std::equal(pts[0].begin(), pts[0].end(), pts[1].begin(),
                    [](const FeaturePoint& a, const FeaturePoint& b) { return a.pt == b.pt; });
  }
  EXPECT_GT(total[0], 30);
  EXPECT_GT(total[1], 10);
  EXPECT_GE(changed, 4);  // the false-corner tests change most images' points
}

// A straight edge: n ≈ 22 ≥ g everywhere (the sharp step), so no corner.
TEST(SusanTest, SharpEdgeUsanIsAboutHalfTheMask) {
  const cv::Mat edge = testing::Edge(40, 40, 20.5);
  for (int x = 16; x <= 24; ++x) EXPECT_GE(SusanUsanArea(edge, x, 20, 60), 18.5) << x;
}

// Smith's tests on hand-made USANs: c over the 7×7 neighbourhood, the nucleus 1, the rest 0 unless
// set. Each verdict must also hold for the 7 other rotations and reflections of the USAN (the
// definitions are symmetric: the walk's axis and its rounding of halves away from zero are).
struct Usan {
  std::array<float, 49> c{};
  Usan() { Set(0, 0, 1); }
  Usan& Set(int dx, int dy, float v) {
    c[(dy + 3) * 7 + dx + 3] = v;
    return *this;
  }
};

void ExpectVerdict(const Usan& u, bool want, const char* what) {
  for (int sym = 0; sym < 8; ++sym) {
    std::array<float, 49> t{};
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx) {
        int x = (sym & 1) ? -dx : dx, y = (sym & 2) ? -dy : dy;
        if (sym & 4) std::swap(x, y);
        t[(y + 3) * 7 + x + 3] = u.c[(dy + 3) * 7 + dx + 3];
      }
    EXPECT_EQ(SusanFalseCornerTests(t), want) << what << ", symmetry " << sym;
  }
}

// Centroid: |m/n|² > ½ strictly. USAN: the nucleus, (1, 1), (2, 2), (−1, 0), (1, 0) and (0, ±1)
// at ½: n = 6, m = (3, 3), so |m/n|² = ½ exactly; (3, 3), outside the mask, completes the walk.
TEST(SusanTest, SmithCentroidTestIsStrict) {
  Usan u;
  u.Set(1, 1, 1).Set(2, 2, 1).Set(3, 3, 1).Set(-1, 0, 1).Set(1, 0, 1);
  u.Set(0, -1, 0.5f).Set(0, 1, 0.5f);
  ExpectVerdict(u, false, "|m/n|² = ½");
  // c at (dx, dy) raised by δ: 2|m|² − n² = 12δ(dx + dy − 1) + δ²(2dx² + 2dy² − 1).
  const float delta = 1.0f / 1024;
  Usan below = u, above = u;
  below.Set(-1, -1, delta);  // −36δ + 3δ² < 0
  above.Set(2, 1, delta);    // 24δ + 9δ² > 0
  ExpectVerdict(below, false, "just under ½");
  ExpectVerdict(above, true, "just over ½");
  // The symmetric blob: its centroid is the nucleus.
  Usan blob;
  for (const cv::Point& d : SusanMask())
    if (d.x * d.x + d.y * d.y <= 2) blob.Set(d.x, d.y, 1);
  ExpectVerdict(blob, false, "centred blob");
}

// Contiguity: the three similarities along the walk must sum to more than 2.9 (Smith: > 290 on
// his 0–100 table). USAN along +x: the nucleus, (1, 0), (2, 0) and (3, 0) at v.
TEST(SusanTest, SmithContiguitySumsThreePixelsAboveTwoPointNine) {
  for (auto [v, want] : {std::pair(0.85f, false), std::pair(0.89f, false), std::pair(0.91f, true),
                         std::pair(0.95f, true), std::pair(1.0f, true)}) {
    Usan u;
    u.Set(1, 0, 1).Set(2, 0, 1).Set(3, 0, v);
    ExpectVerdict(u, want, ("sum 2 + " + std::to_string(v)).c_str());
  }
  // The sum, not each pixel: 0.95 + 0.96 + 1 > 2.9, but 1 + 1 + 0.85 is not.
  Usan u;
  u.Set(1, 0, 0.95f).Set(2, 0, 0.96f).Set(3, 0, 1);
  ExpectVerdict(u, true, "0.95 + 0.96 + 1");
  // A gap next to the nucleus with the far pixels similar: rejected.
  Usan gap;
  gap.Set(1, 0, 0).Set(2, 0, 1).Set(3, 0, 1).Set(3, 1, 1).Set(3, -1, 1);
  ExpectVerdict(gap, false, "gap at (1, 0)");
}

// The walk reaches (3, 3), outside the 37-pixel mask: the diagonal USAN (1, 1), (2, 2) is kept only
// when (3, 3) is similar too.
TEST(SusanTest, SmithContiguityWalkLeavesTheMask) {
  Usan u;
  u.Set(1, 1, 1).Set(2, 2, 1);
  ExpectVerdict(u, false, "(3, 3) dissimilar");
  u.Set(3, 3, 1);
  ExpectVerdict(u, true, "(3, 3) similar");
}

// Minor-axis offsets round(k·f), halves away from zero: with m = (4, 2), f = ½, the walk is (1, 1),
// (2, 1), (3, 2); rounding halves down would read (1, 0) and (3, 1), dissimilar here. USAN: the
// nucleus, (1, 1), (2, 1), (2, 0) at ½ (m = (4, 2)) and (3, 2) outside the mask.
TEST(SusanTest, SmithContiguityRoundsHalvesAwayFromZero) {
  Usan u;
  u.Set(1, 1, 1).Set(2, 1, 1).Set(2, 0, 0.5f).Set(3, 2, 1);
  ExpectVerdict(u, true, "walk (1, 1), (2, 1), (3, 2)");
  u.Set(3, 2, 0);
  ExpectVerdict(u, false, "(3, 2) dissimilar");
  // The dominant axis is x only where |m_y| < |m_x|; ties walk the diagonal (either axis does).
  Usan tie;
  tie.Set(1, 1, 1).Set(2, 2, 1).Set(3, 3, 1).Set(1, 0, 1).Set(0, 1, 1);
  ExpectVerdict(tie, true, "diagonal tie");
}

// Smith's corner finder as his program computes it (SUSAN 2l, susan_corners with its defaults),
// written here from its definitions, in integers on a table of similarities in units of 1/q: his
// table is SmithTable (q = 100). n = Σ b over the 37-pixel mask (q for the nucleus), candidates
// n < 18.5·q, integer first moments m, the centroid test |m|² > ⌊n²/2⌋, the walk as in
// SusanFalseCornerTests with his rounding (a ± 0.5 truncated, by sign), its sum > ⌊2.9·q⌋ (his
// 290), R = 18.5·q − n, 7×7 suppression (pixels before in raster order strictly, after it or
// equal) and a 5-px border.
struct SusanTable {
  int64_t q;
  std::array<int64_t, 511> b;  // similarity for I(r0) − I(r) + 255, in units of 1/q
  bool float_response = false;  // R = g − n in single precision, as the detector (not Smith) has it
};

// His table: ⌊100·exp(−(d/t)⁶)⌋ evaluated in single precision as his program does (so differences
// up to ≈ 0.46t give 99, not 100).
SusanTable SmithTable(int t) {
  SusanTable tab{100, {}, false};
  for (int d = -255; d <= 255; ++d) {
    float x = static_cast<float>(d) / static_cast<float>(t);
    x = x * x;
    x = x * x * x;
    tab.b[d + 255] =
        static_cast<int>(static_cast<float>(100.0 * std::exp(-static_cast<double>(x))));
  }
  return tab;
}

// The detector's table in fixed point, as it sums n: its float values rounded to units of 2⁻²⁰;
// and its response, g − n in single precision.
SusanTable FineTable(double t) {
  SusanTable tab{int64_t{1} << 20, {}, true};
  for (int d = -255; d <= 255; ++d) {
    const float c = static_cast<float>(std::exp(-std::pow(d / t, 6)));
    tab.b[d + 255] = std::lround(c * static_cast<double>(tab.q));
  }
  return tab;
}

struct SmithCorner {
  cv::Point pt;
  double r;  // R in units of 1/q (float_response: in grey-level units)
};

std::vector<SmithCorner> SmithSusanCorners(const cv::Mat& v, const SusanTable& tab) {
  auto round_half_out = [](double a) { return static_cast<int>(a < 0 ? a - 0.5 : a + 0.5); };
  const int64_t max_no = 37 * tab.q / 2, contiguous = 29 * tab.q / 10;
  const int border = 5, h = 3;
  std::vector<double> r(v.total(), 0);
  auto at = [&](int x, int y) -> double& { return r[static_cast<size_t>(y) * v.cols + x]; };
  for (int y = border; y < v.rows - border; ++y)
    for (int x = border; x < v.cols - border; ++x) {
      auto sim = [&](int dx, int dy) {
        return tab.b[v.at<uchar>(y, x) - v.at<uchar>(y + dy, x + dx) + 255];
      };
      int64_t n = 0, mx = 0, my = 0;
      for (const cv::Point& d : SusanMask()) {
        const int64_t c = sim(d.x, d.y);
        n += c, mx += c * d.x, my += c * d.y;
      }
      if (n >= max_no || !(mx * mx + my * my > n * n / 2)) continue;
      int64_t sum = 0;
      for (int k = 1; k <= 3; ++k) {
        if (my * my < mx * mx) {
          const float f = static_cast<float>(my) / static_cast<float>(std::abs(mx));
          sum += sim(k * (mx > 0 ? 1 : -1), round_half_out(static_cast<float>(k) * f));
        } else {
          const float f = static_cast<float>(mx) / static_cast<float>(std::abs(my));
          sum += sim(round_half_out(static_cast<float>(k) * f), k * (my > 0 ? 1 : -1));
        }
      }
      if (sum <= contiguous) continue;
      at(x, y) =
          tab.float_response
              ? 18.5f - static_cast<float>(static_cast<double>(n) / static_cast<double>(tab.q))
              : static_cast<double>(max_no - n);
    }
  std::vector<SmithCorner> out;
  for (int y = border; y < v.rows - border; ++y)
    for (int x = border; x < v.cols - border; ++x) {
      const double c = at(x, y);
      bool keep = c > 0;
      for (int dy = -h; dy <= h && keep; ++dy)
        for (int dx = -h; dx <= h && keep; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const double q = at(x + dx, y + dy);
          keep = (dy < 0 || (dy == 0 && dx < 0)) ? c > q : c >= q;
        }
      if (keep) out.push_back({cv::Point(x, y), c});
    }
  return out;
}

// Points common to the two (both in raster order).
int Common(const std::vector<SmithCorner>& a, const std::vector<FeaturePoint>& b) {
  int n = 0;
  for (const SmithCorner& c : a)
    n += std::any_of(b.begin(), b.end(),
                     [&](const FeaturePoint& p) { return p.pt == cv::Point2f(c.pt); });
  return n;
}

// The detector set up as Smith's program (t, 7×7 suppression, 5-px border), tests on or off.
SusanOptions SmithSetup(double t, bool tests) {
  SusanOptions o;
  o.t = t;
  o.nms_radius = 3;
  o.border = 5;
  o.max_points = 1000000;
  o.false_corner_tests = tests;
  return o;
}

std::vector<FeaturePoint> DetectSorted(const cv::Mat& v, const SusanOptions& o) {
  std::vector<FeaturePoint> pts;
  SusanDetector(o).Detect(v, &pts);
  std::sort(pts.begin(), pts.end(), [](const FeaturePoint& a, const FeaturePoint& b) {
    return a.pt.y != b.pt.y ? a.pt.y < b.pt.y : a.pt.x < b.pt.x;
  });
  return pts;
}

// Flat regions at levels 50 apart (2.5t at t = 20): every similarity is exactly 0 or 1 in both
// tables, so the detector with the tests must give Smith's points and responses exactly.
TEST(SusanTest, FalseCornerTestsGiveSmithsProgramsPoints) {
  const int t = 20;
  const int levels[] = {30, 80, 130, 180, 230};
  int total = 0, total_untested = 0;
  for (int trial = 0; trial < 6; ++trial) {
    std::mt19937 rng(11 + trial);
    auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    cv::Mat v(90, 120, CV_8UC1, cv::Scalar(levels[uni(0, 4)]));
    for (int s = 0; s < 14; ++s) {
      const cv::Scalar level(levels[uni(0, 4)]);
      const int kind = uni(0, 3);
      const cv::Point p(uni(0, v.cols - 1), uni(0, v.rows - 1));
      if (kind == 0) {  // a polygon of 3–5 vertices around p
        std::vector<cv::Point> poly;
        for (int k = uni(3, 5); k > 0; --k)
          poly.emplace_back(p.x + uni(-25, 25), p.y + uni(-25, 25));
        cv::fillPoly(v, std::vector<std::vector<cv::Point>>{poly}, level, cv::LINE_8);
      } else if (kind == 1) {  // a rectangle
        cv::rectangle(v, cv::Rect(p.x, p.y, uni(1, 30), uni(1, 30)), level, cv::FILLED);
      } else if (kind == 2) {  // a line 1–3 px wide
        cv::line(v, p, cv::Point(uni(0, v.cols - 1), uni(0, v.rows - 1)), level, uni(1, 3),
                 cv::LINE_8);
      } else {  // a spot of 1–3 px
        cv::rectangle(v, cv::Rect(p.x, p.y, uni(1, 3), uni(1, 3)), level, cv::FILLED);
      }
    }
    const std::vector<SmithCorner> want = SmithSusanCorners(v, SmithTable(t));
    const std::vector<FeaturePoint> got = DetectSorted(v, SmithSetup(t, true));
    ASSERT_EQ(got.size(), want.size()) << "trial " << trial;
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].pt, cv::Point2f(want[i].pt)) << "trial " << trial;
      EXPECT_NEAR(got[i].response, want[i].r / 100.0, 1e-4) << "trial " << trial;
    }
    total += static_cast<int>(got.size());
    total_untested += static_cast<int>(DetectSorted(v, SmithSetup(t, false)).size());
  }
  EXPECT_GT(total, 50);
  EXPECT_GT(total_untested, total);  // the tests rejected some
}

// On a rendered frame (t = 60): the transcription of Smith's program on the detector's own table
// (FineTable) gives exactly the detector's points with the tests, so the two compute the same
// tests; on his table (1/100, truncated) the points differ a little. Returns the counts: his
// program, the detector set up as it with and without the tests, the points common to his and the
// detector's with the tests, and the detector in the paper's setup (5×5 suppression, 4-px border)
// with and without them.
std::array<long, 7> CompareOnFrame(const cv::Mat& v, double t, const std::string& what) {
  const std::vector<FeaturePoint> on = DetectSorted(v, SmithSetup(t, true));
  const std::vector<SmithCorner> fine = SmithSusanCorners(v, FineTable(t));
  EXPECT_EQ(static_cast<size_t>(Common(fine, on)), fine.size()) << what;
  EXPECT_EQ(on.size(), fine.size()) << what;
  const std::vector<SmithCorner> smith = SmithSusanCorners(v, SmithTable(static_cast<int>(t)));
  SusanOptions paper;
  paper.t = t;
  paper.max_points = 1000000;
  SusanOptions paper_on = paper;
  paper_on.false_corner_tests = true;
  return {static_cast<long>(smith.size()),
          static_cast<long>(on.size()),
          static_cast<long>(DetectSorted(v, SmithSetup(t, false)).size()),
          static_cast<long>(Common(smith, on)),
          static_cast<long>(DetectSorted(v, paper_on).size()),
          static_cast<long>(DetectSorted(v, paper).size()),
          0};
}

TEST(SusanTest, FalseCornerTestsAsSmithsProgramOnARenderedFrame) {
  const cv::Mat v = cv::imread("tests/data/paper_v_000.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(v.empty());
  const std::array<long, 7> n = CompareOnFrame(v, 60, "paper_v_000");
  EXPECT_GT(n[1], 10);
  EXPECT_LT(n[1], n[2]);  // the tests reject points here
}

// Measurement, not run by default: CompareOnFrame on every frame of a directory written by
// `mvrp render --all`, printing the counts. MVRP_SUSAN_FRAMES=DIR [MVRP_SUSAN_T=60]
//   build/tests/mvrp_vision_tests --gtest_also_run_disabled_tests --gtest_filter='*CountsOnFrames'
TEST(SusanTest, DISABLED_CountsOnFrames) {
  const char* dir = std::getenv("MVRP_SUSAN_FRAMES");
  ASSERT_TRUE(dir && *dir) << "set MVRP_SUSAN_FRAMES";
  const double t = std::getenv("MVRP_SUSAN_T") ? std::atof(std::getenv("MVRP_SUSAN_T")) : 60;
  std::vector<cv::String> files;
  cv::glob(std::string(dir) + "/frame_*.png", files);
  ASSERT_FALSE(files.empty());
  std::printf("t %g\nframe smith tests_7x7 plain_7x7 common tests_5x5 plain_5x5\n", t);
  std::array<long, 7> sum{};
  for (const cv::String& f : files) {
    const std::array<long, 7> n = CompareOnFrame(VChannel(cv::imread(f, cv::IMREAD_COLOR)), t, f);
    std::printf("%s %ld %ld %ld %ld %ld %ld\n", f.substr(f.size() - 8, 4).c_str(), n[0], n[1], n[2],
                n[3], n[4], n[5]);
    for (int i = 0; i < 7; ++i) sum[i] += n[i];
  }
  std::printf("all %ld %ld %ld %ld %ld %ld\n", sum[0], sum[1], sum[2], sum[3], sum[4], sum[5]);
}

// An anti-aliased edge of high contrast (> 2t): its middle pixels match neither side, their USAN
// is the edge line itself and plain SUSAN fires along it. Smith's false-corner tests remove those
// (most of them: the USAN centroid lies near the nucleus) while keeping a square corner.
TEST(SusanTest, BlurredEdgeFalseCornersRemovedByTheOptionalTests) {
  const cv::Mat blurred = testing::Edge(80, 60, 40.3, 20, 20, 240);  // tilted, anti-aliased
  SusanOptions plain;
  plain.t = 25;
  SusanOptions tested = plain;
  tested.false_corner_tests = true;
  std::vector<FeaturePoint> pts, pts_tested;
  SusanDetector(plain).Detect(blurred, &pts);
  EXPECT_GE(pts.size(), 8u);
  SusanDetector(tested).Detect(blurred, &pts_tested);
  EXPECT_LE(pts_tested.size(), pts.size() / 2) << pts.size();
  SusanDetector(tested).Detect(testing::Rectangle(80, 60, 20.5, 15.5, 60.5, 45.5), &pts);
  EXPECT_EQ(pts.size(), 4u);
}

TEST(SusanTest, OptionsCheck) {
  SusanOptions o;
  EXPECT_EQ(o.Check(), "");
  o.g = 40;
  EXPECT_EQ(o.Check(), "g: expected > 1 and <= 37, got 40");
}

}  // namespace
}  // namespace mvrp
