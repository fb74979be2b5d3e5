// A replay as an MCAP file Foxglove opens with no plugins (docs/foxglove.md):
// JSON messages with their JSON schemas, on
//   /robot_description  std_msgs/String: the compiled robot's URDF, once
//   /tf                 foxglove.FrameTransforms: every link in its parent
//                       link (and the root in "world"), per frame
//   /joint_states       sensor_msgs/JointState: the achieved q, per frame
//   /joint_targets      sensor_msgs/JointState: the targets, per frame
// at the replay clock's times (the log's, from 0).
//
// Ports: in  the robot model, the replay's frames;
//        out one .mcap file (mcap_writer.h).
// Called by `egotwin replay --mcap`.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "replay/pipeline/replay_engine.h"
#include "replay/report/mcap_writer.h"
#include "twin/kinematics.h"

namespace egotwin::replay {

class ReplayMcap {
 public:
  ReplayMcap(const std::string& path, std::shared_ptr<const twin::RobotModel> model);
  void add(const ReplayFrame& frame);
  void close();

 private:
  std::shared_ptr<const twin::RobotModel> model_;
  McapWriter mcap_;
  twin::KinematicsData data_;
  std::uint16_t description_ = 0, tf_ = 0, states_ = 0, targets_ = 0;
  bool described_ = false;
  std::string names_;   // the joint names as a JSON array, once
  std::string buffer_;  // one message, reused
};

}  // namespace egotwin::replay
