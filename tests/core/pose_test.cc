#include "sss/core/pose.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace sss {
namespace {

TEST(PoseTest, YawOnlyRotatesNorthToEast) {
  const Eigen::Matrix3d r = RotationFromRollPitchYaw({0.0, 0.0, std::numbers::pi / 2});
  const Eigen::Vector3d forward_in_world = r * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(forward_in_world.x(), 0.0, 1e-12);
  EXPECT_NEAR(forward_in_world.y(), 1.0, 1e-12);  // heading 90 deg points east
}

TEST(PoseTest, PositiveRollPutsStarboardDown) {
  const Eigen::Matrix3d r = RotationFromRollPitchYaw({0.1, 0.0, 0.0});
  EXPECT_GT((r * Eigen::Vector3d::UnitY()).z(), 0.09);
}

TEST(PoseTest, PositivePitchPutsNoseUp) {
  const Eigen::Matrix3d r = RotationFromRollPitchYaw({0.0, 0.1, 0.0});
  EXPECT_LT((r * Eigen::Vector3d::UnitX()).z(), -0.09);
}

TEST(PoseTest, EulerRoundTrip) {
  for (double roll : {-2.0, -0.3, 0.0, 0.7, 3.0})
    for (double pitch : {-1.2, -0.1, 0.0, 0.4, 1.5})
      for (double yaw : {-3.1, -1.0, 0.0, 2.0, 3.1}) {
        const Eigen::Vector3d rpy(roll, pitch, yaw);
        const Eigen::Vector3d back = RollPitchYawFromRotation(RotationFromRollPitchYaw(rpy));
        EXPECT_NEAR(back.x(), roll, 1e-9);
        EXPECT_NEAR(back.y(), pitch, 1e-9);
        EXPECT_NEAR(back.z(), yaw, 1e-9);
      }
}

TEST(PoseTest, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3 * std::numbers::pi / 2), -std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapAngle(0.25), 0.25, 1e-15);
}

TEST(PoseTest, InterpolateHalfway) {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation() = Eigen::Vector3d(2.0, 4.0, -6.0);
  b.linear() = RotationFromRollPitchYaw({0.0, 0.0, 1.0});
  const Eigen::Isometry3d mid = InterpolatePose(a, b, 0.5);
  EXPECT_TRUE(mid.translation().isApprox(Eigen::Vector3d(1.0, 2.0, -3.0)));
  EXPECT_NEAR(RollPitchYawFromRotation(mid.rotation()).z(), 0.5, 1e-12);
}

}  // namespace
}  // namespace sss
