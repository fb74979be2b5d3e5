// Named hand poses (open, fist, pinch, ...) from a YAML file: pose name ->
// joint name -> angle (rad). One file per hand model covers both sides;
// assets/models/<hand>/poses.yaml holds the embedded hands' known poses.
//
// Ports: in  a poses file; out HandPose list; throws ModelError naming the
//        file, line and field.
// Called by the embedded-model checks and, later, demos and the audit.
#pragma once

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

#include "twin/robot_model.h"

namespace egotwin::twin {

struct HandPose {
  std::string name;
  std::map<std::string, double> joints;  // joint name -> rad (or m)
};

std::vector<HandPose> loadHandPoses(const std::string& path);
const HandPose& findHandPose(const std::vector<HandPose>& poses, const std::string& name,
                             const std::string& path);

// Sets the coordinates of the pose's joints that `model` has (a pose file
// names both sides' joints) and then the mimic followers; returns how many
// joints it set. Values outside a joint's limits throw std::out_of_range.
int applyHandPose(const RobotModel& model, const HandPose& pose, Eigen::VectorXd& q);

}  // namespace egotwin::twin
