// The boom's geometry (sim/boom.h): the rest pose is the asset's, follow aims the axis at the
// receptacle within the limits, the telescope slides along the axis, and the occlusion test finds
// exactly the segments that cross the boom's triangles.
#include "sim/scene/boom.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "estimator/imaging_model.h"

namespace mvrp {
namespace {

Eigen::Vector3d Apply(const Eigen::Matrix4d& m, const Eigen::Vector3d& p) {
  return (m * p.homogeneous()).head<3>();
}

TEST(Boom, RestPoseIsTheAssetsAndExtensionSlidesAlongTheAxis) {
  BoomPose rest;
  for (const auto& m : BoomTransforms(rest)) EXPECT_TRUE(m.isApprox(Eigen::Matrix4d::Identity()));
  BoomPose out = rest;
  out.extension_m = 4;
  const auto t = BoomTransforms(out);
  const double a = DegToRad(kBoomRestPitchDeg);
  const Eigen::Vector3d tip =
      BoomPivotTanker() + 15 * Eigen::Vector3d(0, -std::cos(a), -std::sin(a));
  EXPECT_TRUE(Apply(t[0], tip).isApprox(tip));
  EXPECT_TRUE(Apply(t[1], tip).isApprox(tip + 4 * Eigen::Vector3d(0, -std::cos(a), -std::sin(a))));
  EXPECT_TRUE(t[1].isApprox(t[2]));
}

TEST(Boom, FollowAimsAtTheReceptacleWithinTheLimits) {
  BoomOptions o;
  o.enabled = true;
  o.receptacle_uav = Eigen::Vector3d(1.0, 2.0, 0.6);
  o.max_extension_m = 100;
  o.max_pitch_deg = 90;
  o.max_roll_deg = 90;
  const Pose tanker{0, 30, 14, 0, 0, 0};
  const Eigen::Matrix4d uav_from_tanker = UavFromTanker(tanker);
  const BoomPose p = BoomPoseAt(o, 0, 1, uav_from_tanker);
  const auto t = BoomTransforms(p);
  // The nozzle end (15 m + extension along the rest axis) lands on the receptacle.
  const double a = DegToRad(kBoomRestPitchDeg);
  const Eigen::Vector3d axis(0, -std::cos(a), -std::sin(a));
  const Eigen::Vector3d end = Apply(t[1], BoomPivotTanker() + 15 * axis);
  const Eigen::Vector3d rec = Apply(Eigen::Matrix4d(uav_from_tanker.inverse()), o.receptacle_uav);
  EXPECT_LT((end - rec).norm(), 1e-9);
  EXPECT_GT(p.roll_deg, 0);  // the receptacle is toward +X
  // Limits clamp.
  ASSERT_GT(p.extension_m, 0.1);
  ASSERT_GT(p.pitch_deg, 40);
  o.max_extension_m = 0.1;
  o.max_pitch_deg = 40;
  const BoomPose c = BoomPoseAt(o, 0, 1, uav_from_tanker);
  EXPECT_EQ(c.extension_m, 0.1);
  EXPECT_EQ(c.pitch_deg, 40);
}

TEST(Boom, ScheduleRunsFromFromToToOverTheFrames) {
  BoomOptions o;
  o.follow = false;
  o.from = {30, -10, 0};
  o.to = {70, 10, 4};
  const Eigen::Matrix4d id = Eigen::Matrix4d::Identity();
  EXPECT_EQ(BoomPoseAt(o, 0, 11, id).pitch_deg, 30);
  EXPECT_NEAR(BoomPoseAt(o, 5, 11, id).roll_deg, 0, 1e-12);
  EXPECT_NEAR(BoomPoseAt(o, 10, 11, id).extension_m, 4, 1e-12);
}

TEST(Boom, OcclusionIsTheSegmentCrossingTheTriangles) {
  // One triangle in the plane y = 0 around the origin; the camera at y = -10.
  MeshData tri;
  tri.positions = {-1, 0, -1, 1, 0, -1, 0, 0, 1};
  tri.normals = {0, 1, 0, 0, 1, 0, 0, 1, 0};
  tri.colors = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  tri.indices = {0, 1, 2};
  Eigen::Matrix4d camera_from_tanker = Eigen::Matrix4d::Identity();
  camera_from_tanker(1, 3) = 10;  // tanker origin 10 m along camera y: eye at tanker y = -10
  const std::vector<Eigen::Vector3d> beacons = {
      {0, 5, 0},       // behind the triangle
      {0, -5, 0},      // in front of it
      {3, 5, 0},       // beside it
      {0.8, 5, 0.9}};  // behind, the line passes beside the apex (at y = 0: x 0.53, z 0.6)
  const auto hidden =
      BeaconsBehindBoom({tri}, {Eigen::Matrix4d::Identity()}, camera_from_tanker, beacons);
  EXPECT_EQ(hidden, (std::vector<bool>{true, false, false, false}));
  // Moved out of the way by its transform, it hides nothing.
  Eigen::Matrix4d away = Eigen::Matrix4d::Identity();
  away(0, 3) = 10;
  EXPECT_EQ(BeaconsBehindBoom({tri}, {away}, camera_from_tanker, beacons),
            (std::vector<bool>(4, false)));
}

}  // namespace
}  // namespace mvrp
