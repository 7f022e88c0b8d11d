// External points (issue 14 part 1): the points CSV and visibility readers, and the promise that
// an external detector whose points equal a built-in detector's gives the sweep's rows.
#include "sim/pipeline/external.h"
#include "sim/pipeline/sweep.h"
#include "sim/report/frames.h"
#include "sim/report/summary.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/scene/scene_renderer.h"
#include "tests/sim/frames_csv.h"
#include "vision/detector.h"
#include "vision/v_channel.h"

namespace mvrp {
namespace {

namespace fs = std::filesystem;
const std::string kPaper = std::string(MVRP_SOURCE_DIR) + "/scenes/paper.yaml";

std::string WriteTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("mvrp_external_" + name);
  std::ofstream(p) << text;
  return p.string();
}

TEST(PointsCsv, ReadsFramesInFileOrderWithOptionalScore) {
  const std::string p =
      WriteTemp("ok.csv", "frame,u,v,score\n2,10.5,20,3\n0, 1,2\n\n# c\n2,7,8,1\n");
  std::map<int, std::vector<ExternalPoint>> pts;
  ASSERT_EQ(ReadPointsCsv(p, 5, &pts), "");
  ASSERT_EQ(pts.size(), 2u);
  ASSERT_EQ(pts[2].size(), 2u);
  EXPECT_EQ(pts[2][0].uv, Eigen::Vector2d(10.5, 20));
  EXPECT_EQ(pts[2][0].score, 3);
  EXPECT_EQ(pts[2][1].uv, Eigen::Vector2d(7, 8));
  EXPECT_EQ(pts[0][0].uv, Eigen::Vector2d(1, 2));
}

TEST(PointsCsv, ErrorsNameFileLineColumnAndKey) {
  std::map<int, std::vector<ExternalPoint>> pts;
  const std::string a = WriteTemp("bad_u.csv", "frame,u,v\n0,1,2\n1,abc,2\n");
  EXPECT_EQ(ReadPointsCsv(a, 5, &pts), a + ":3:3: u: expected a finite number, got 'abc'");
  const std::string b = WriteTemp("bad_frame.csv", "9,1,2\n");
  EXPECT_EQ(ReadPointsCsv(b, 5, &pts),
            b + ":1:1: frame: expected a frame number within 0..4, got '9'");
  const std::string c = WriteTemp("bad_cols.csv", "1,2\n");
  EXPECT_NE(
      ReadPointsCsv(c, 5, &pts).find(c + ":1:1: expected frame,u,v[,score][,sigma_u,sigma_v]"),
      std::string::npos);
  const std::string e = WriteTemp("bad_sigma.csv", "frame,u,v,sigma_u,sigma_v\n0,1,2,0.5,0\n");
  EXPECT_EQ(ReadPointsCsv(e, 5, &pts),
            e + ":2:11: sigma_v: expected a standard deviation in (0, 1000] px, got '0'");
  const std::string one = WriteTemp("one_sigma.csv", "frame,u,v,sigma_u,sigma_v\n0,1,2,0.5\n");
  EXPECT_EQ(ReadPointsCsv(one, 5, &pts),
            one + ":2:1: sigma_v: missing (sigma_u given; a point has both)");
  const std::string h = WriteTemp("bad_header.csv", "frame,u,v,sigma\n0,1,2,3\n");
  EXPECT_NE(ReadPointsCsv(h, 5, &pts).find(h + ":1:1: expected the header"), std::string::npos);
  const std::string d = WriteTemp("nan.csv", "1,2,nan\n");
  EXPECT_EQ(ReadPointsCsv(d, 5, &pts), d + ":1:5: v: expected a finite number, got 'nan'");
  EXPECT_NE(ReadPointsCsv("/nonexistent/p.csv", 5, &pts).find("/nonexistent/p.csv: cannot read"),
            std::string::npos);
}

// Per-point standard deviations by header or by position (6 columns).
TEST(PointsCsv, SigmaColumns) {
  std::map<int, std::vector<ExternalPoint>> pts;
  const std::string a = WriteTemp("sig5.csv", "frame,u,v,sigma_u,sigma_v\n1,10,20,0.5,0.25\n");
  ASSERT_EQ(ReadPointsCsv(a, 5, &pts), "");
  ASSERT_EQ(pts[1].size(), 1u);
  EXPECT_EQ(pts[1][0].uv, Eigen::Vector2d(10, 20));
  EXPECT_EQ(pts[1][0].sigma_u, 0.5);
  EXPECT_EQ(pts[1][0].sigma_v, 0.25);
  EXPECT_EQ(pts[1][0].score, 0);
  const std::string b = WriteTemp("sig6.csv", "2,10,20,7,0.5,0.25\n");
  ASSERT_EQ(ReadPointsCsv(b, 5, &pts), "");
  EXPECT_EQ(pts[2][0].score, 7);
  EXPECT_EQ(pts[2][0].sigma_v, 0.25);
}

TEST(VisibilityCsv, NeedsEveryBeaconOfEachFrameAndTheFramesAsked) {
  Visibility vis;
  const std::string a = WriteTemp("vis.csv", "frame,beacon,u,v,depth,visible\n0,0,1,2,3,1\n");
  EXPECT_EQ(ReadVisibilityCsv(a, 7, 100, &vis),
            a + ": frame 0: no row for beacon 1 (expected one row for each of the scene's 7 "
                "beacons)");
  const std::string b = WriteTemp("vis2.csv", "frame,beacon,u,v,depth,in_view\n");
  EXPECT_NE(ReadVisibilityCsv(b, 7, 100, &vis).find(b + ":1:1: expected the header"),
            std::string::npos);
  const std::string c =
      WriteTemp("vis3.csv", "frame,beacon,u,v,depth,visible\n3,0,1,2,3,0\n3,1,1,2,3,1\n");
  ASSERT_EQ(ReadVisibilityCsv(c, 2, 100, &vis), "");
  EXPECT_EQ(vis.at(3), (std::vector<bool>{false, true}));
  EXPECT_EQ(CheckVisibilityCovers(c, vis, {3}), "");
  EXPECT_EQ(CheckVisibilityCovers(c, vis, {3, 4}), c + ": no rows for frame 4");
}

// Points equal to what harris extracts, given as an external detector named harris, give the
// sweep's harris rows (every column but the timings).
TEST(EstimateExternal, BuiltInDetectorsPointsGiveTheSweepsRows) {
  Scene scene;
  ASSERT_EQ(LoadScene(kPaper, &scene), "");
  const std::vector<int> frames = {0, 1, 2, 3, 4, 5, 30, 31, 70};
  SweepConfig sc;
  sc.detectors = {"harris"};
  sc.frames = frames;
  SweepResult sweep;
  ASSERT_EQ(RunSweep(scene, sc, &sweep), "");

  std::string err;
  auto renderer = SceneRenderer::Create(scene, &err);
  ASSERT_TRUE(renderer) << err;
  auto detector = CreateDetector("harris", DetectorParamsFor(scene, "harris"), &err, nullptr);
  ASSERT_TRUE(detector) << err;
  std::string csv = "frame,u,v,score,sigma_u,sigma_v\n";  // the points' own uncertainty too
  Visibility visible;
  RenderedFrame frame;
  cv::Mat v;
  std::vector<FeaturePoint> pts;
  char line[128];
  for (int f : frames) {
    renderer->Render(f, scene.trajectory[f], &frame);
    visible[f] = frame.beacon_visible;
    VChannel(frame.rgb, &v);
    detector->Extract(v, ImageNoiseDn(v), &pts);
    for (const auto& p : pts) {
      ASSERT_EQ(p.cov_uv, 0.0f) << "harris' model is isotropic: two sigmas say all";
      std::snprintf(line, sizeof line, "%d,%.9g,%.9g,%.9g,%.17g,%.17g\n", f, p.pt.x, p.pt.y,
                    p.response, std::sqrt(double(p.cov_uu)), std::sqrt(double(p.cov_vv)));
      csv += line;
    }
  }
  std::map<int, std::vector<ExternalPoint>> points;
  ASSERT_EQ(ReadPointsCsv(WriteTemp("harris.csv", csv), static_cast<int>(scene.trajectory.size()),
                          &points),
            "");
  auto estimate = [&](const std::string& name, SweepResult* out) {
    PointsSource source(scene, frames, points, visible, -1e300, "points");
    auto chain = DetectorChain::CreateExternal(scene, name, PriorPose(scene, scene.trajectory[0]));
    return CollectRows(&source, {chain.get()}, EstimatorOptions(scene), {}, out);
  };
  SweepResult given;
  ASSERT_EQ(estimate("harris", &given), "");
  EXPECT_EQ(WithoutTimings(FramesCsv(given.rows)), WithoutTimings(FramesCsv(sweep.rows)));
  EXPECT_EQ(given.truth_csv, sweep.truth_csv);
  // And a different name only renames the rows.
  ASSERT_EQ(estimate("my-blob", &given), "");
  for (const auto& r : given.rows) EXPECT_EQ(r.detector, "my-blob");
}

}  // namespace
}  // namespace mvrp

namespace mvrp {
namespace {

// Issue 21 item 9: CR-only line ends (old Mac, some exporters) and a UTF-8 byte-order mark
// (spreadsheets) are the same points as LF; whether a score column exists is reported (so that
// --min-score can refuse a file without one).
TEST(PointsCsv, LineEndsAndByteOrderMarksReadTheSame) {
  const std::string rows = "frame,u,v,score\n0,1.5,2,3\n1,4,5,6\n1,7,8,9\n";
  std::string cr = rows, crlf;
  std::replace(cr.begin(), cr.end(), '\n', '\r');
  for (char c : rows) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  std::map<int, std::vector<ExternalPoint>> lf_pts, cr_pts, bom_pts, crlf_pts;
  bool score = false;
  ASSERT_EQ(ReadPointsCsv(WriteTemp("lf.csv", rows), 5, &lf_pts, &score), "");
  EXPECT_TRUE(score);
  ASSERT_EQ(ReadPointsCsv(WriteTemp("cr.csv", cr), 5, &cr_pts), "");
  ASSERT_EQ(ReadPointsCsv(WriteTemp("crlf.csv", crlf), 5, &crlf_pts), "");
  ASSERT_EQ(ReadPointsCsv(WriteTemp("bom.csv", "\xEF\xBB\xBF" + rows), 5, &bom_pts), "");
  for (const auto* p : {&cr_pts, &crlf_pts, &bom_pts}) {
    ASSERT_EQ(p->size(), 2u);
    ASSERT_EQ(p->at(1).size(), 2u);
    EXPECT_EQ(p->at(1)[1].uv, Eigen::Vector2d(7, 8));
    EXPECT_EQ(p->at(0)[0].score, 3);
  }
  std::map<int, std::vector<ExternalPoint>> three;
  ASSERT_EQ(ReadPointsCsv(WriteTemp("three.csv", "0,1,2\n1,3,4\n"), 5, &three, &score), "");
  EXPECT_FALSE(score);
  // An error in a CR-only file names its line.
  const std::string bad = WriteTemp("bad_cr.csv", "0,1,2\r1,x,4\r");
  EXPECT_EQ(ReadPointsCsv(bad, 5, &three), bad + ":2:3: u: expected a finite number, got 'x'");
}

// Issue 21 item 12: 50 MiB of blank lines are skipped without holding a line each.
TEST(PointsCsv, MegabytesOfBlankLinesAreSkipped) {
  const std::string p = WriteTemp("blank.csv", std::string(50u << 20, '\n') + "0,1,2\n");
  std::map<int, std::vector<ExternalPoint>> pts;
  ASSERT_EQ(ReadPointsCsv(p, 5, &pts), "");
  ASSERT_EQ(pts.at(0).size(), 1u);
  fs::remove(p);
}

// Issue 21 item 9: a visibility file with one beacon's row twice and another's missing has the
// right number of rows per frame, but is refused, naming the duplicate.
TEST(VisibilityCsv, ADuplicatedRowIsNotAMissingOne) {
  Visibility vis;
  const std::string p = WriteTemp(
      "vis_dup.csv", "frame,beacon,u,v,depth,visible\n0,0,1,2,3,1\n0,0,1,2,3,1\n0,2,1,2,3,0\n");
  EXPECT_EQ(ReadVisibilityCsv(p, 3, 10, &vis),
            p + ":3:3: beacon: frame 0 has a row for beacon 0 already (line 2); expected one row "
                "per frame and beacon");
  // Frames beyond the run's are not kept (a whole render's truth.csv for a shorter run).
  const std::string q =
      WriteTemp("vis_far.csv", "frame,beacon,u,v,depth,visible\n1,0,1,2,3,1\n999999,0,1,2,3,1\n");
  ASSERT_EQ(ReadVisibilityCsv(q, 1, 10, &vis), "");
  EXPECT_EQ(vis.size(), 1u);
  EXPECT_EQ(vis.count(1), 1u);
}

// Issue 21 item 16: a 300-byte detector name is refused up front (it would name the TUM files).
TEST(DetectorName, LongNamesAreRefusedWithTheirLength) {
  EXPECT_EQ(CheckDetectorName(std::string(100, 'a')), "");
  EXPECT_NE(CheckDetectorName(std::string(300, 'a')).find("at most 100 characters"),
            std::string::npos);
}

}  // namespace
}  // namespace mvrp
