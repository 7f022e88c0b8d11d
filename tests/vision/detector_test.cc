// Registry (vision/detector.h) and every registered detector on synthetic V images: small bright
// discs with a non-integer centre, a rectangle's corners, a flat image and straight edges.
#include "vision/detector.h"

#include <algorithm>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/vision/synthetic.h"

namespace mvrp {
namespace {

const cv::Point2f kCentre(40.3f, 27.6f);

std::vector<FeaturePoint> Detect(const std::string& name, const cv::Mat& v,
                                 const DetectorParams& params = {}) {
  std::string error, bad_key;
  std::unique_ptr<Detector> d = CreateDetector(name, params, &error, &bad_key);
  EXPECT_TRUE(d) << name << ": " << error;
  std::vector<FeaturePoint> out;
  if (d) d->Detect(v, &out);
  return out;
}

double Nearest(const std::vector<FeaturePoint>& pts, cv::Point2f p) {
  double best = 1e9;
  for (const FeaturePoint& f : pts) best = std::min(best, static_cast<double>(cv::norm(f.pt - p)));
  return best;
}

bool IsBase(const std::string& name) { return name.find('+') == std::string::npos; }
bool IsFit(const std::string& name) { return name.find("+fit") != std::string::npos; }
bool IsSubpix(const std::string& name) { return name.find("+subpix") != std::string::npos; }

TEST(DetectorRegistry, NamesIncludeEveryBaseAndItsRefinedVariants) {
  const std::vector<std::string> names = DetectorNames();
  for (const char* base : {"harris", "susan", "fast", "fast9-cv", "harris-cv", "shi-tomasi-cv"}) {
    EXPECT_THAT(names, ::testing::Contains(std::string(base)));
    EXPECT_THAT(names, ::testing::Contains(std::string(base) + "+subpix"));
    EXPECT_THAT(names, ::testing::Contains(std::string(base) + "+fit"));
  }
  EXPECT_EQ(names.size(), 18u);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
}

TEST(DetectorRegistry, EveryNameCreatesWithItsNameAndResolvedParams) {
  for (const std::string& name : DetectorNames()) {
    std::string error = "x", bad_key = "x";
    std::unique_ptr<Detector> d = CreateDetector(name, {}, &error, &bad_key);
    ASSERT_TRUE(d) << name << ": " << error;
    EXPECT_EQ(d->name(), name);
    EXPECT_EQ(error, "");
    EXPECT_EQ(bad_key, "");
    const DetectorParams params = d->Params();
    EXPECT_EQ(params.at("max_points"), 200) << name;
    EXPECT_EQ(params.count("subpix_radius"), IsSubpix(name) ? 1u : 0u) << name;
    EXPECT_EQ(params.count("fit_radius"), IsFit(name) ? 1u : 0u) << name;
    // Feeding the resolved values back gives the same detector.
    std::unique_ptr<Detector> again = CreateDetector(name, params, &error, &bad_key);
    ASSERT_TRUE(again) << name << ": " << error;
    EXPECT_EQ(again->Params(), params);
  }
}

TEST(DetectorRegistry, ParamsOverrideDefaults) {
  std::string error, bad_key;
  auto d = CreateDetector("harris+subpix", {{"k", 0.05}, {"subpix_radius", 3}}, &error, &bad_key);
  ASSERT_TRUE(d) << error;
  EXPECT_EQ(d->Params().at("k"), 0.05);
  EXPECT_EQ(d->Params().at("subpix_radius"), 3);
  auto f = CreateDetector("harris+fit", {{"k", 0.05}, {"fit_max_rms", 12}}, &error, &bad_key);
  ASSERT_TRUE(f) << error;
  EXPECT_EQ(f->name(), "harris+fit");
  EXPECT_EQ(f->Params().at("k"), 0.05);
  EXPECT_EQ(f->Params().at("fit_max_rms"), 12);
  auto s = CreateDetector("susan", {{"false_corner_tests", 1}, {"t", 30}}, &error, &bad_key);
  ASSERT_TRUE(s) << error;
  EXPECT_EQ(s->Params().at("false_corner_tests"), 1);
  EXPECT_EQ(s->Params().at("t"), 30);
}

// Every detector takes `sigma_px` (its nominal pixel noise for the integrity check); the default
// comes from a table by name that falls back through "+stage" suffixes (a future "harris+fit"
// gets harris's).
TEST(DetectorRegistry, SigmaPxIsEveryDetectorsOptionWithADefaultByName) {
  for (const std::string& name : DetectorNames()) {
    std::string error, bad_key;
    auto d = CreateDetector(name, {}, &error, &bad_key);
    ASSERT_TRUE(d) << error;
    EXPECT_EQ(d->nominal_sigma_px(), DefaultSigmaPx(name)) << name;
    EXPECT_GT(d->nominal_sigma_px(), 0.0) << name;
    EXPECT_EQ(d->Params().count("sigma_px"), 0u) << "not the detector's own option";
    auto e = CreateDetector(name, {{"sigma_px", 0.42}}, &error, &bad_key);
    ASSERT_TRUE(e) << name << ": " << error;
    EXPECT_EQ(e->nominal_sigma_px(), 0.42) << name;
    EXPECT_EQ(e->Params(), d->Params()) << "sigma_px changes nothing in the detection";
    EXPECT_EQ(CreateDetector(name, {{"sigma_px", 0}}, &error, &bad_key), nullptr);
    EXPECT_EQ(bad_key, "sigma_px");
    EXPECT_THAT(error, ::testing::HasSubstr("expected a finite number > 0, got 0"));
  }
  // A name not in the table falls back through its +stage suffixes; +fit has its own entries.
  EXPECT_EQ(DefaultSigmaPx("harris+subpix+fit"), DefaultSigmaPx("harris+subpix"));
  EXPECT_EQ(DefaultSigmaPx("harris+other"), DefaultSigmaPx("harris"));
  EXPECT_LT(DefaultSigmaPx("harris+fit"), DefaultSigmaPx("harris+subpix")) << "the model fit";
  EXPECT_EQ(DefaultSigmaPx("no-such-detector"), 1.0);
  EXPECT_GT(DefaultSigmaPx("susan"), DefaultSigmaPx("harris")) << "SUSAN's rim bias";
  std::string error, bad_key;
  EXPECT_EQ(CreateDetector("fast", {{"sigma", 1}}, &error, &bad_key), nullptr);
  EXPECT_THAT(error, ::testing::HasSubstr("sigma_px")) << "listed among the valid keys";
}

TEST(DetectorRegistry, UnknownNameListsKnownNames) {
  std::string error, bad_key = "x";
  EXPECT_EQ(CreateDetector("sift", {}, &error, &bad_key), nullptr);
  EXPECT_EQ(bad_key, "");
  EXPECT_THAT(error, ::testing::HasSubstr("expected"));
  EXPECT_THAT(error, ::testing::HasSubstr("got \"sift\""));
  EXPECT_THAT(error, ::testing::HasSubstr("susan+subpix"));
}

TEST(DetectorRegistry, UnknownAndInvalidKeysAreErrorsNamingTheKey) {
  struct Case {
    std::string name;
    DetectorParams params;
    std::string bad_key;
    std::string text;
  };
  const std::vector<Case> cases = {
      {"harris", {{"sigmaa", 1}}, "sigmaa", "unknown key"},
      {"harris", {{"k", 0.2}}, "k", "expected 0.04 to 0.06, got 0.2"},
      {"harris", {{"nms_radius", 1.5}}, "nms_radius", "expected an integer, got 1.5"},
      {"susan", {{"false_corner_tests", 2}}, "false_corner_tests", "expected 0 or 1, got 2"},
      {"susan", {{"t", 0}}, "t", "got 0"},
      {"susan", {{"border", 2}}, "border", "expected 3 to 1000"},
      {"fast", {{"arc", 8}}, "arc", "expected 9 to 16, got 8"},
      {"fast", {{"subpix_radius", 3}}, "subpix_radius", "unknown key"},
      {"fast+subpix", {{"subpix_radius", 0}}, "subpix_radius", "expected 1 to 15, got 0"},
      {"fast+subpix", {{"threshold", -1}}, "threshold", "expected 0 to 254, got -1"},
      {"fast+subpix", {{"fit_radius", 5}}, "fit_radius", "unknown key"},
      {"fast+fit", {{"fit_radius", 2}}, "fit_radius", "expected 3 to 12, got 2"},
      {"fast+fit", {{"subpix_radius", 3}}, "subpix_radius", "unknown key"},
      {"susan+fit", {{"fit_drop_rejected", 2}}, "fit_drop_rejected", "expected 0 or 1, got 2"},
      {"harris-cv", {{"ksize", 4}}, "ksize", "expected an odd number, got 4"},
      {"shi-tomasi-cv", {{"quality", 0}}, "quality", "got 0"},
      {"fast9-cv", {{"max_points", 0}}, "max_points", "got 0"},
  };
  for (const Case& c : cases) {
    std::string error, bad_key;
    EXPECT_EQ(CreateDetector(c.name, c.params, &error, &bad_key), nullptr) << c.name;
    EXPECT_EQ(bad_key, c.bad_key) << c.name;
    EXPECT_THAT(error, ::testing::HasSubstr("expected")) << c.name;
    EXPECT_THAT(error, ::testing::HasSubstr(c.text)) << c.name;
  }
}

TEST(Detectors, NothingOnAFlatImage) {
  const cv::Mat flat(60, 80, CV_8UC1, cv::Scalar(128));
  for (const std::string& name : DetectorNames()) EXPECT_TRUE(Detect(name, flat).empty()) << name;
}

// Each algorithm's definition gives no corner on a straight edge (pixel-aligned step): Harris,
// R = −k·Tr² < 0; SUSAN, n ≈ 22 ≥ g; FAST-12, at most 9 contiguous pixels differ.
TEST(Detectors, NothingOnAStraightStepEdge) {
  const cv::Mat vertical = testing::Edge(80, 60, 40.5);
  cv::Mat horizontal;
  cv::transpose(testing::Edge(60, 80, 30.5), horizontal);
  for (const std::string& name : DetectorNames()) {
    EXPECT_TRUE(Detect(name, vertical).empty()) << name;
    EXPECT_TRUE(Detect(name, horizontal).empty()) << name;
  }
}

// An anti-aliased tilted edge: still nothing for the gradient-based detectors and FAST.
TEST(Detectors, NothingOnAnAntiAliasedTiltedEdgeExceptSusan) {
  const cv::Mat edge = testing::Edge(80, 60, 40.3, 20);
  for (const std::string& name : DetectorNames()) {
    if (name.rfind("susan", 0) == 0) continue;  // see SusanTest.BlurredEdge*
    EXPECT_TRUE(Detect(name, edge).empty()) << name;
  }
}

// The paper's detectors and the baselines find a small bright disc: the strongest point within
// 1 px of the true centre (40.3, 27.6), and the +subpix and +fit variants within 0.1 px.
// Exceptions by definition: on a flat-topped disc of radius >= 2 SUSAN's smallest USANs are the
// rim pixels (their intermediate values match nothing), so it fires on the rim (tested below);
// fast9-cv's non-maximum suppression needs a strictly larger score than all 8 neighbours and drops
// the equal-score plateau of the radius-2 disc, and its radius-3 maxima sit on the rim; harris-cv's
// 7×7 box window (sized for radius 3) puts the radius-1 disc's peak on a diagonal neighbour.
TEST(Detectors, FindSmallDiscs) {
  for (double radius : {1.0, 2.0, 3.0}) {
    const cv::Mat disc = testing::Disc(80, 60, kCentre.x, kCentre.y, radius);
    for (const std::string& name : DetectorNames()) {
      const bool susan = name.rfind("susan", 0) == 0, fast9 = name.rfind("fast9-cv", 0) == 0;
      if (radius >= 2 && (susan || fast9)) continue;
      const std::vector<FeaturePoint> pts = Detect(name, disc);
      if (radius == 1 && name == "harris-cv") {
        ASSERT_FALSE(pts.empty());
        EXPECT_LT(cv::norm(pts[0].pt - kCentre), 1.5);
        continue;
      }
      ASSERT_FALSE(pts.empty()) << name << " r=" << radius;
      EXPECT_LT(cv::norm(pts[0].pt - kCentre), IsBase(name) ? 1.0 : 0.1) << name << " r=" << radius;
    }
  }
}

TEST(Detectors, SusanFiresOnTheRimOfFlatDiscsAndSubpixAndFitMoveToTheCentre) {
  for (double radius : {2.0, 3.0}) {
    const cv::Mat disc = testing::Disc(80, 60, kCentre.x, kCentre.y, radius);
    const std::vector<FeaturePoint> pts = Detect("susan", disc);
    ASSERT_FALSE(pts.empty());
    for (const FeaturePoint& p : pts) EXPECT_LT(cv::norm(p.pt - kCentre), radius + 0.8);
    EXPECT_LT(Nearest(Detect("susan+subpix", disc), kCentre), 0.1) << radius;
    EXPECT_LT(Nearest(Detect("susan+fit", disc), kCentre), 0.1) << radius;
  }
}

// Beacons as rendered: Gaussian blobs on the grey hull.
TEST(Detectors, FindGaussianBlobsOnTheHull) {
  for (double sigma : {0.8, 1.2, 2.0}) {
    cv::Mat v(60, 80, CV_8UC1, cv::Scalar(130));
    testing::AddBlob(&v, kCentre.x, kCentre.y, sigma, 255);
    for (const std::string& name : DetectorNames()) {
      const std::vector<FeaturePoint> pts = Detect(name, v);
      ASSERT_FALSE(pts.empty()) << name << " sigma=" << sigma;
      EXPECT_LT(cv::norm(pts[0].pt - kCentre), IsBase(name) ? 1.0 : 0.1)
          << name << " sigma=" << sigma;
    }
  }
}

// A rectangle's four corners. SUSAN localises them within 1 px. The window-based detectors put
// the response peak inside the corner, along its bisector, by about their window size (measured
// 2.1 px for harris σ = 2 and shi-tomasi-cv, 3.5 px for harris-cv's 7×7 box), so their tolerance is
// larger. FAST-12 by definition finds no 90° corner (11 contiguous at most), fast9-cv none on the
// pixel-aligned one (equal scores along the corner's diagonal neighbours).
TEST(Detectors, FindRectangleCorners) {
  const std::vector<cv::Point2f> corners = {
      {20.3f, 15.7f}, {60.2f, 15.7f}, {20.3f, 45.4f}, {60.2f, 45.4f}};
  const cv::Mat rect = testing::Rectangle(80, 60, 20.3, 15.7, 60.2, 45.4);
  const std::map<std::string, double> tolerance = {{"harris", 2.5},
                                                   {"susan", 1.0},
                                                   {"fast9-cv", 2.0},
                                                   {"harris-cv", 4.0},
                                                   {"shi-tomasi-cv", 2.5}};
  for (const std::string& name : DetectorNames()) {
    const std::string base = name.substr(0, name.find('+'));
    const std::vector<FeaturePoint> pts = Detect(name, rect);
    if (base == "fast") {
      EXPECT_TRUE(pts.empty()) << name;
      continue;
    }
    EXPECT_EQ(pts.size(), 4u) << name;
    for (const cv::Point2f& c : corners) EXPECT_LT(Nearest(pts, c), tolerance.at(base)) << name;
  }
}

TEST(Detectors, MaxPointsKeepsTheStrongest) {
  cv::Mat v(120, 160, CV_8UC1, cv::Scalar(100));
  for (int i = 0; i < 12; ++i)
    testing::AddBlob(&v, 15 + 12 * i, 20 + 7 * (i % 4), 1.0, 140 + 9 * i);
  for (const std::string& name : DetectorNames()) {
    const std::vector<FeaturePoint> all = Detect(name, v);
    const std::vector<FeaturePoint> few = Detect(name, v, {{"max_points", 3}});
    ASSERT_GE(all.size(), 3u) << name;
    ASSERT_EQ(few.size(), 3u) << name;
    for (size_t i = 0; i < 3; ++i) EXPECT_EQ(few[i].response, all[i].response) << name;
    for (size_t i = 1; i < all.size(); ++i) EXPECT_GE(all[i - 1].response, all[i].response);
  }
}

TEST(Detectors, RepeatedCallsGiveTheSameResult) {
  const cv::Mat a = testing::Disc(80, 60, kCentre.x, kCentre.y, 1.5);
  const cv::Mat b = testing::Rectangle(90, 70, 20.3, 15.7, 60.2, 45.4);
  for (const std::string& name : DetectorNames()) {
    std::string error, bad_key;
    auto d = CreateDetector(name, {}, &error, &bad_key);
    std::vector<FeaturePoint> first, second, other;
    d->Detect(a, &first);
    d->Detect(b, &other);  // another size in between
    d->Detect(a, &second);
    ASSERT_EQ(first.size(), second.size()) << name;
    for (size_t i = 0; i < first.size(); ++i) {
      EXPECT_EQ(first[i].pt, second[i].pt) << name;
      EXPECT_EQ(first[i].response, second[i].response) << name;
    }
  }
}

}  // namespace
}  // namespace mvrp
