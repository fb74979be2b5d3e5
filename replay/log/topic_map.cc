#include "replay/log/topic_map.h"

#include "replay/log/ros_message.h"
#include "twin/yaml_file.h"

namespace egotwin::replay {

namespace {

PoseTopic poseTopic(const twin::YamlField& f) {
  PoseTopic p;
  if (f.node.IsScalar()) {
    p.topic = f.text();
    return p;
  }
  if (!f.node.IsMap()) f.fail("expected a topic name, or {topic, child_frame, frame} for a TF topic");
  f.allowOnly({"topic", "child_frame", "frame"});
  p.topic = f["topic"].text();
  if (f.has("child_frame")) p.child_frame = f["child_frame"].text();
  if (f.has("frame")) p.frame = f["frame"].text();
  return p;
}

std::string oneOf(const twin::YamlField& f, const std::string& fallback, std::initializer_list<const char*> valid) {
  if (!f.node.IsDefined()) return fallback;
  const std::string v = f.text();
  std::string names;
  for (const char* x : valid) {
    if (v == x) return v;
    names += (names.empty() ? "" : ", ") + std::string(x);
  }
  f.fail("'" + v + "' is not one of " + names);
}

}  // namespace

TopicMap readTopicMap(const std::string& path) {
  const YAML::Node root = twin::loadYamlFile(path, "topic map");
  const twin::YamlField top{root, "", path};
  top.allowOnly({"robot_state", "headset", "controller_left", "controller_right", "glove_left", "glove_right",
                 "gloves", "convention", "controllers_relative_to", "glove_units", "time"});
  TopicMap m;
  m.file = path;
  if (top.has("robot_state")) m.robot_state = top["robot_state"].text();
  if (top.has("headset")) m.headset = poseTopic(top["headset"]);
  if (top.has("controller_left")) m.controller[0] = poseTopic(top["controller_left"]);
  if (top.has("controller_right")) m.controller[1] = poseTopic(top["controller_right"]);
  if (top.has("glove_left")) m.glove[0] = top["glove_left"].text();
  if (top.has("glove_right")) m.glove[1] = top["glove_right"].text();
  if (top.has("gloves")) {
    const twin::YamlField g = top["gloves"];
    if (!g.node.IsSequence()) g.fail("expected a list of manus_ros2_msgs/ManusGlove topics");
    for (std::size_t i = 0; i < g.node.size(); ++i) m.gloves.push_back(g.at(i).text());
  }
  m.convention = oneOf(top["convention"], m.convention, {"ros", "openxr", "unity"});
  m.controllers_relative_to = oneOf(top["controllers_relative_to"], m.controllers_relative_to, {"headset", "world"});
  m.glove_units = oneOf(top["glove_units"], m.glove_units, {"deg", "rad"});
  m.time = oneOf(top["time"], m.time, {"header", "receive"});
  return m;
}

TopicMap defaultTopicMap(const RosBag& bag) {
  TopicMap m;
  for (const BagTopic& t : bag.topics()) {
    const std::string type = ros::canonicalTypeName(t.type);
    if (t.name == "/joint_states" && type == "sensor_msgs/JointState") m.robot_state = t.name;
    if (type == "manus_ros2_msgs/ManusGlove") m.gloves.push_back(t.name);
  }
  return m;
}

}  // namespace egotwin::replay
