// A robot hand's skeleton from its forward kinematics: the palm as the
// wrist, and per finger the origins of its moving links out to the tip
// link, so the overlay draws robot and human fingers alike.
//
// Ports: in  RobotModel, link poses (twin::forwardKinematics), a side;
//        out twin::HandSkeleton in the world.
// Called by `egotwin render` and the dataset export for the robot's overlay.
#pragma once

#include "twin/hand_side.h"
#include "twin/hand_skeleton.h"
#include "twin/kinematics.h"
#include "twin/robot_model.h"

namespace egotwin::retarget {

// The hand's links (its palm and five tips) as fingertipOptions() finds
// them on a DG-5F or an Inspire; throws std::invalid_argument when the
// model has no such hand on that side.
class RobotHandSkeleton {
 public:
  RobotHandSkeleton(const twin::RobotModel& model, twin::HandSide side);
  // Per finger: the moving links' origins from the palm out (joints that
  // share an origin within 3 mm, as a finger's spread and flex do, count
  // once), then the tip link's origin.
  twin::HandSkeleton operator()(const twin::KinematicsData& data) const;

 private:
  int palm_ = -1;
  std::array<std::vector<int>, twin::kSkeletonFingers> links_;  // per finger, palm side first
};

}  // namespace egotwin::retarget
