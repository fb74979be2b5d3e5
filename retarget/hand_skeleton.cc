#include "retarget/hand_skeleton.h"

#include <algorithm>
#include <stdexcept>

#include "retarget/fingertip_retarget.h"

namespace egotwin::retarget {

RobotHandSkeleton::RobotHandSkeleton(const twin::RobotModel& model, twin::HandSide side) {
  const FingertipOptions hand = fingertipOptions(model, side);
  palm_ = model.linkIndex(hand.palm_link);
  // Where each link sits in the model's zero pose, for merging coincident joints.
  twin::KinematicsData zero(model);
  twin::forwardKinematics(model, Eigen::VectorXd::Zero(model.nq), zero);
  for (int f = 0; f < twin::kSkeletonFingers; ++f) {
    const int tip = model.linkIndex(hand.tip_links[f]);
    std::vector<int> chain;  // tip first
    for (int l = tip; l != palm_; l = model.link_parent[l]) {
      if (l < 0) throw std::invalid_argument(hand.tip_links[f] + " is not below " + hand.palm_link);
      const int j = model.link_joint[l];
      if (l == tip || (j >= 0 && model.joint_q[j] >= 0)) chain.push_back(l);
    }
    std::reverse(chain.begin(), chain.end());
    for (int l : chain) {
      const bool coincident =
          !links_[f].empty() &&
          (zero.X_WL[l].translation() - zero.X_WL[links_[f].back()].translation()).norm() < 3e-3;
      if (coincident) links_[f].back() = l;  // keep the outer one (the tip, when the tip sits on a joint)
      else links_[f].push_back(l);
    }
  }
}

twin::HandSkeleton RobotHandSkeleton::operator()(const twin::KinematicsData& data) const {
  twin::HandSkeleton s;
  s.wrist = data.X_WL[palm_].translation();
  for (int f = 0; f < twin::kSkeletonFingers; ++f)
    for (int l : links_[f]) s.fingers[f].push_back(data.X_WL[l].translation());
  return s;
}

}  // namespace egotwin::retarget
