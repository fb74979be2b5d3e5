// Which topics of a ROS 2 bag hold what a teleop log needs: a small YAML
// file (docs/log-format.md, "ROS 2 bags"), or the defaults a bag's own
// topics give.
//
// Ports: in  a topic-map YAML file, or a bag's topic list;
//        out TopicMap, to the rosbag2 importer (rosbag_importer.cc).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "replay/log/rosbag.h"

namespace egotwin::replay {

// A pose source: a geometry_msgs/PoseStamped (or TransformStamped) topic,
// or a tf2_msgs/TFMessage topic and the transform in it with this child
// frame (and, when given, this parent frame).
struct PoseTopic {
  std::string topic;
  std::string child_frame;  // TF only: the transform's child_frame_id
  std::string frame;        // TF only, optional: its header.frame_id
};

struct TopicMap {
  std::string file;  // where it was read from; "" for the defaults

  std::string robot_state;                          // sensor_msgs/JointState: the robot's measured joints
  std::optional<PoseTopic> headset;                 // the headset in the world
  std::array<std::optional<PoseTopic>, 2> controller;  // [side]
  // [side]: std_msgs Float64MultiArray / Float32MultiArray (20 values, Manus
  // slot order) or manus_ros2_msgs/ManusGlove (its side must agree).
  std::array<std::string, 2> glove;
  // manus_ros2_msgs/ManusGlove topics whose hand each message's `side`
  // names (the MANUS node numbers its topics in discovery order, not by hand).
  std::vector<std::string> gloves;

  std::string convention = "ros";           // the poses' axes: ros (REP 103), openxr or unity
  std::string controllers_relative_to = "headset";  // headset (as the native log) or world
  std::string glove_units = "deg";          // of array gloves: deg or rad (ManusGlove is deg)
  std::string time = "header";              // header (stamp, else receive time) or receive
};

// Reads a topic map. Throws twin::ModelError naming the file, line and key
// for an unknown key or a value of the wrong kind.
TopicMap readTopicMap(const std::string& path);

// The map a bag gets without one: `/joint_states` (a JointState) as the
// robot's joints, every manus_ros2_msgs/ManusGlove topic as `gloves`.
TopicMap defaultTopicMap(const RosBag& bag);

}  // namespace egotwin::replay
