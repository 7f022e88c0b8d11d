// Per-frame truth: projections from the imaging model, the renderer's visibility, the CSV rows.
#include "sim/scene/truth.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "sim/scene/scene.h"

namespace mvrp {
namespace {

Scene Paper() {
  Scene s;
  EXPECT_EQ(LoadScene(std::string(MVRP_SOURCE_DIR) + "/scenes/paper.yaml", &s), "");
  return s;
}

TEST(FrameTruth, ProjectsWithTheImagingModel) {
  const Scene s = Paper();
  const Pose X = s.trajectory[10];
  const auto t = FrameTruth(s, X);
  ASSERT_EQ(t.size(), 7u);
  const Eigen::Matrix4d M = CameraFromTanker(X, s.pitch_deg);
  for (size_t i = 0; i < t.size(); ++i) {
    const Projection p = Project(s.intrinsics, M, s.beacons[i]);
    EXPECT_EQ(t[i].uv, p.uv);
    EXPECT_EQ(t[i].depth, p.depth);
    EXPECT_TRUE(t[i].in_view);
    EXPECT_TRUE(t[i].visible) << "without a render, visible = in view";
  }
}

TEST(FrameTruth, RenderedVisibilityHidesButNeverAddsBeacons) {
  const Scene s = Paper();
  std::vector<bool> rendered(7, true);
  rendered[2] = false;
  const auto t = FrameTruth(s, s.trajectory[0], &rendered);
  EXPECT_FALSE(t[2].visible);
  EXPECT_TRUE(t[2].in_view);
  EXPECT_TRUE(t[3].visible);
  // A beacon behind the camera is neither in view nor visible, whatever the flags say.
  const auto behind = FrameTruth(s, Pose{0, -60, -40, 0, 0, 0}, &rendered);
  for (const auto& b : behind) EXPECT_FALSE(b.visible || b.in_view);
}

TEST(FrameTruth, CsvRows) {
  const Scene s = Paper();
  EXPECT_EQ(TruthCsvHeader("visible"), "frame,beacon,u,v,depth,visible\n");
  const auto truth = FrameTruth(s, s.trajectory[70]);
  const std::string rows = TruthCsvRows(70, truth, true);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 7);
  std::istringstream in(rows);
  std::string line;
  for (int b = 0; std::getline(in, line); ++b) {
    int frame = -1, beacon = -1, vis = -1;
    double u = 0, v = 0, depth = 0;
    ASSERT_EQ(
        std::sscanf(line.c_str(), "%d,%d,%lf,%lf,%lf,%d", &frame, &beacon, &u, &v, &depth, &vis), 6)
        << line;
    EXPECT_EQ(frame, 70);
    EXPECT_EQ(beacon, b);
    EXPECT_NEAR(u, truth[b].uv.x(), 5e-5);
    EXPECT_NEAR(v, truth[b].uv.y(), 5e-5);
    EXPECT_NEAR(depth, truth[b].depth, 5e-5);
    EXPECT_EQ(vis, 1);
  }
}

}  // namespace
}  // namespace mvrp
