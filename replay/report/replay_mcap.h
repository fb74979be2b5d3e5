// A replay as an MCAP file Foxglove opens with no plugins (docs/foxglove.md):
// JSON messages with their JSON schemas, on
//   /robot_description  std_msgs/String: the compiled robot's URDF, once
//   /tf                 foxglove.FrameTransforms: every link in its parent
//                       link (and the root in "world"), per frame
//   /joint_states       sensor_msgs/JointState: the achieved q, per frame
//   /joint_targets      sensor_msgs/JointState: the targets, per frame
// at the replay clock's times (the log's, from 0). The audit and the render
// add channels of their own (audit_mcap.h, the render job's images).
//
// Ports: in  the robot model, the replay's frames, other JSON messages;
//        out one .mcap file (mcap_writer.h).
// Called by `egotwin replay --mcap`, the audit's and the render's MCAP.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "replay/pipeline/replay_engine.h"
#include "replay/report/mcap_writer.h"
#include "twin/kinematics.h"

namespace egotwin::replay {

class ReplayMcap {
 public:
  ReplayMcap(const std::string& path, std::shared_ptr<const twin::RobotModel> model);
  void add(const ReplayFrame& frame);
  // A further JSON channel: its topic, its schema's name and JSON schema
  // (added once per name).
  std::uint16_t channel(const std::string& topic, const std::string& schema_name, const nlohmann::json& schema);
  // One JSON message on it, at `t` s.
  void write(std::uint16_t channel, double t, const std::string& json);
  void close();

 private:
  std::shared_ptr<const twin::RobotModel> model_;
  McapWriter mcap_;
  twin::KinematicsData data_;
  std::uint16_t description_ = 0, tf_ = 0, states_ = 0, targets_ = 0;
  bool described_ = false;
  std::map<std::string, std::uint16_t> schemas_;  // by name
  std::string names_;   // the joint names as a JSON array, once
  std::string buffer_;  // one message, reused
};

}  // namespace egotwin::replay
