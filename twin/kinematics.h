// Forward kinematics and Jacobians on a RobotModel (Pinocchio-style free
// functions filling a preallocated KinematicsData).
//
// Ports: in  RobotModel, q (nq);
//        out X_WL for every link and X_WF for every frame; 6 x nq Jacobians.
// Called by the Bullet world's checks, arm IK, the audit and the renderer.
// W is the robot's root link frame.
#pragma once

#include <Eigen/Geometry>

#include <vector>

#include "twin/robot_model.h"

namespace egotwin::twin {

// The robot's state, apart from the model.
struct RobotState {
  Eigen::VectorXd q;   // rad or m, (nq)
  Eigen::VectorXd qd;  // rad/s or m/s, (nq)
};

struct KinematicsData {
  explicit KinematicsData(const RobotModel& model);
  std::vector<Eigen::Isometry3d> X_WL;  // per link
  std::vector<Eigen::Isometry3d> X_WF;  // per frame
};

// Joint motion: the child link frame in the joint frame at coordinate value v.
Eigen::Isometry3d jointMotion(JointType type, const Eigen::Vector3d& axis, double v);

// Fills data.X_WL and data.X_WF. q is used as given (mimic followers are not
// recomputed: call model.applyMimic first where that is wanted).
void forwardKinematics(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData& data);

// Geometric Jacobian of the point p_LP fixed to `link`, in world axes: rows
// 0-2 map qd to the point's linear velocity, rows 3-5 to the link's angular
// velocity. One column per coordinate (mimic followers have their own).
// Needs forwardKinematics() on the same q first. J is resized to 6 x nq.
void linkJacobian(const RobotModel& model, const KinematicsData& data, int link,
                  const Eigen::Vector3d& p_LP, Eigen::Matrix<double, 6, Eigen::Dynamic>& J);
void frameJacobian(const RobotModel& model, const KinematicsData& data, int frame,
                   Eigen::Matrix<double, 6, Eigen::Dynamic>& J);

}  // namespace egotwin::twin
