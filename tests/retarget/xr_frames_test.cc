#include "retarget/xr_frames.h"

#include <gtest/gtest.h>

namespace egotwin::retarget {
namespace {

TEST(XrFrames, OpenXrAxesBecomeRobotAxes) {
  const Eigen::Matrix3d R = robotFromOpenXr();
  EXPECT_TRUE((R * Eigen::Vector3d(0, 0, -1)).isApprox(Eigen::Vector3d::UnitX()));  // forward
  EXPECT_TRUE((R * Eigen::Vector3d(-1, 0, 0)).isApprox(Eigen::Vector3d::UnitY()));  // left
  EXPECT_TRUE((R * Eigen::Vector3d(0, 1, 0)).isApprox(Eigen::Vector3d::UnitZ()));   // up
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);  // both right-handed
}

TEST(XrFrames, PoseConversionKeepsTheMotion) {
  // A controller 0.3 m ahead and yawed 90 degrees left (about +Y in OpenXR).
  Eigen::Isometry3d X_xr = Eigen::Isometry3d::Identity();
  X_xr.translation() << 0, 0, -0.3;
  X_xr.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Isometry3d X = openXrToRobot(X_xr);
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(0.3, 0, 0)));
  EXPECT_TRUE(X.linear().isApprox(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix()));
}

TEST(XrFrames, UnityMirrorsZ) {
  Eigen::Isometry3d X_unity = Eigen::Isometry3d::Identity();
  X_unity.translation() << 0.1, 0.2, 0.3;  // Unity: +z forward
  const Eigen::Isometry3d X = unityToOpenXr(X_unity);
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(0.1, 0.2, -0.3)));
  EXPECT_TRUE(openXrToRobot(X).translation().isApprox(Eigen::Vector3d(0.3, -0.1, 0.2)));
}

}  // namespace
}  // namespace egotwin::retarget
