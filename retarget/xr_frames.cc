#include "retarget/xr_frames.h"

namespace egotwin::retarget {

Eigen::Matrix3d robotFromOpenXr() {
  Eigen::Matrix3d R;
  R << 0, 0, -1,  //
      -1, 0, 0,   //
      0, 1, 0;
  return R;
}

Eigen::Isometry3d openXrToRobot(const Eigen::Isometry3d& X_xr) {
  const Eigen::Matrix3d R = robotFromOpenXr();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R * X_xr.linear() * R.transpose();
  X.translation() = R * X_xr.translation();
  return X;
}

Eigen::Isometry3d unityToOpenXr(const Eigen::Isometry3d& X_unity) {
  const Eigen::Matrix3d S = Eigen::Vector3d(1, 1, -1).asDiagonal();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = S * X_unity.linear() * S;
  X.translation() = S * X_unity.translation();
  return X;
}

}  // namespace egotwin::retarget
