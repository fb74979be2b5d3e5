// Frame conventions of XR input: OpenXR (+X right, +Y up, -Z forward,
// right-handed, metres) and Unity (left-handed: z negated relative to
// OpenXR) into the robot convention (+X forward, +Y left, +Z up).
//
// Ports: in  a pose in an XR space; out the same pose in robot axes.
// Called by the wrist-pose retargeting (headset-relative controller poses).
#pragma once

#include <Eigen/Geometry>

namespace egotwin::retarget {

// R_robot_xr = [[0,0,-1],[-1,0,0],[0,1,0]]: the basis change used by
// xr_teleoperate, TeleVision and Bunny-VisionPro (../shared/FACTS.md).
Eigen::Matrix3d robotFromOpenXr();

// X_robot = R X_xr R^T: position and orientation re-expressed in robot axes.
Eigen::Isometry3d openXrToRobot(const Eigen::Isometry3d& X_xr);
// Unity poses first mirror z into OpenXR (S X S with S = diag(1, 1, -1)).
Eigen::Isometry3d unityToOpenXr(const Eigen::Isometry3d& X_unity);

}  // namespace egotwin::retarget
