#include "estimator/matching.h"

#include <gtest/gtest.h>

namespace mvrp {
namespace {

using V = Eigen::Vector2d;

TEST(MatchMutualNearest, PairsEachProjectionWithItsOwnPoint) {
  const std::vector<V> projected = {{10, 10}, {100, 10}, {10, 100}};
  const std::vector<V> extracted = {{12, 100}, {101, 11}, {9, 9}};
  const auto pairs = MatchMutualNearest(projected, {}, extracted);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].beacon, 0);
  EXPECT_EQ(pairs[0].point, 2);
  EXPECT_NEAR(pairs[0].distance_px, std::sqrt(2.0), 1e-12);
  EXPECT_EQ(pairs[1].beacon, 1);
  EXPECT_EQ(pairs[1].point, 1);
  EXPECT_EQ(pairs[2].beacon, 2);
  EXPECT_EQ(pairs[2].point, 0);
  EXPECT_NEAR(pairs[2].distance_px, 2.0, 1e-12);
}

TEST(MatchMutualNearest, NonMutualNeighboursAreNotPaired) {
  // Point 0 at x=6 is nearest to beacon 1 (x=10), but beacon 1's nearest point is point 1 (x=11):
  // beacon 0 (x=0) is nearest to point 0 only from its own side, so it stays unpaired.
  const std::vector<V> projected = {{0, 0}, {10, 0}};
  const std::vector<V> extracted = {{6, 0}, {11, 0}};
  const auto pairs = MatchMutualNearest(projected, {}, extracted);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].beacon, 1);
  EXPECT_EQ(pairs[0].point, 1);
}

TEST(MatchMutualNearest, DistractorsNearAndFarAreIgnored) {
  const std::vector<V> projected = {{50, 50}, {200, 50}};
  const std::vector<V> extracted = {{300, 300}, {53, 50}, {50.5, 50}, {200, 52}};
  const auto pairs = MatchMutualNearest(projected, {}, extracted);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].point, 2);
  EXPECT_EQ(pairs[1].point, 3);
}

TEST(MatchMutualNearest, UnusableBeaconsTakeNoPart) {
  // Beacon 0 would claim the only point but is masked out (e.g. behind the camera).
  const std::vector<V> projected = {{0, 0}, {5, 0}};
  const std::vector<V> extracted = {{0.1, 0}};
  auto pairs = MatchMutualNearest(projected, {true, true}, extracted);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].beacon, 0);
  pairs = MatchMutualNearest(projected, {false, true}, extracted);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].beacon, 1);
  EXPECT_NEAR(pairs[0].distance_px, 4.9, 1e-12);
}

TEST(MatchMutualNearest, MoreBeaconsThanPointsLeavesSomeUnpaired) {
  const std::vector<V> projected = {{0, 0}, {10, 0}, {20, 0}};
  const std::vector<V> extracted = {{9, 0}};
  const auto pairs = MatchMutualNearest(projected, {}, extracted);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].beacon, 1);
  EXPECT_TRUE(MatchMutualNearest(projected, {}, {}).empty());
  EXPECT_TRUE(MatchMutualNearest({}, {}, extracted).empty());
}

}  // namespace
}  // namespace mvrp
