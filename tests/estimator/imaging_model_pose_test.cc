// The additions to the imaging model used by the estimator: pose recovery from a transform.
#include <gtest/gtest.h>

#include "estimator/imaging_model.h"
#include "tests/estimator/paper_scene.h"

namespace mvrp {
namespace {

TEST(PoseFromTransform, InvertsUavFromTankerAndCameraFromTanker) {
  const Pose poses[] = {{0, 80, 60, 0, 0, 0},
                        {1.5, 45, 25, 10, -20, 30},
                        {-3, 60, 40, -170, 80, -100},
                        {2, 50, 30, 179, -60, 175}};
  for (const Pose& X : poses) {
    const Pose a = PoseFromUavFromTanker(UavFromTanker(X));
    const Pose b = PoseFromCameraFromTanker(CameraFromTanker(X, 38.0), 38.0);
    EXPECT_LT(testing::MaxError(a, X), 1e-9);
    EXPECT_LT(testing::MaxError(b, X), 1e-9);
  }
}

TEST(WrapDegrees, WrapsToHalfOpenRange) {
  EXPECT_DOUBLE_EQ(WrapDegrees(190), -170);
  EXPECT_DOUBLE_EQ(WrapDegrees(-180), 180);
  EXPECT_DOUBLE_EQ(WrapDegrees(180), 180);
  EXPECT_DOUBLE_EQ(WrapDegrees(720 + 5), 5);
  EXPECT_DOUBLE_EQ(WrapDegrees(-365), -5);
}

}  // namespace
}  // namespace mvrp
