#include "twin/kinematics.h"

namespace egotwin::twin {

KinematicsData::KinematicsData(const RobotModel& model)
    : X_WL(model.link_name.size(), Eigen::Isometry3d::Identity()),
      X_WF(model.frame_name.size(), Eigen::Isometry3d::Identity()) {}

Eigen::Isometry3d jointMotion(JointType type, const Eigen::Vector3d& axis, double v) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  switch (type) {
    case JointType::kRevolute:
    case JointType::kContinuous: X.linear() = Eigen::AngleAxisd(v, axis).toRotationMatrix(); break;
    case JointType::kPrismatic: X.translation() = axis * v; break;
    case JointType::kFixed: break;
  }
  return X;
}

void forwardKinematics(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData& data) {
  const int nlinks = static_cast<int>(model.link_name.size());
  data.X_WL[0].setIdentity();
  for (int l = 1; l < nlinks; ++l) {
    const int j = model.link_joint[l];
    const int c = model.joint_q[j];
    const Eigen::Isometry3d& X_WP = data.X_WL[model.link_parent[l]];
    if (c < 0) {
      data.X_WL[l] = X_WP * model.joint_X_PJ[j];
    } else {
      data.X_WL[l] = X_WP * model.joint_X_PJ[j] * jointMotion(model.joint_type[j], model.joint_axis[j], q[c]);
    }
  }
  for (std::size_t f = 0; f < model.frame_name.size(); ++f)
    data.X_WF[f] = data.X_WL[model.frame_link[f]] * model.frame_X_LF[f];
}

void linkJacobian(const RobotModel& model, const KinematicsData& data, int link,
                  const Eigen::Vector3d& p_LP, Eigen::Matrix<double, 6, Eigen::Dynamic>& J) {
  J.setZero(6, model.nq);
  const Eigen::Vector3d p_WP = data.X_WL[link] * p_LP;
  for (int l = link; l > 0; l = model.link_parent[l]) {
    const int j = model.link_joint[l];
    const int c = model.joint_q[j];
    if (c < 0) continue;
    // The child link frame shares the joint frame's origin and axis.
    const Eigen::Isometry3d& X_WJ = data.X_WL[l];
    const Eigen::Vector3d axis_W = X_WJ.linear() * model.joint_axis[j];
    if (model.joint_type[j] == JointType::kPrismatic) {
      J.block<3, 1>(0, c) = axis_W;
    } else {
      J.block<3, 1>(0, c) = axis_W.cross(p_WP - X_WJ.translation());
      J.block<3, 1>(3, c) = axis_W;
    }
  }
}

void frameJacobian(const RobotModel& model, const KinematicsData& data, int frame,
                   Eigen::Matrix<double, 6, Eigen::Dynamic>& J) {
  linkJacobian(model, data, model.frame_link[frame], model.frame_X_LF[frame].translation(), J);
}

}  // namespace egotwin::twin
