// ROS 2 bags into the teleop log (importers.h, "rosbag2"): the topic map
// says which topic holds which stream; each message is decoded from the
// definition the bag embeds, else the built-in one (ros_message.h).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>

#include "replay/log/importer_common.h"
#include "replay/log/ros_message.h"
#include "replay/log/rosbag.h"
#include "replay/log/topic_map.h"

namespace egotwin::replay::importers {

namespace {

using ros::RosValue;

constexpr double kPi = 3.14159265358979323846;

// A pose with its time in ns (rebased to seconds at the end).
struct StampedPose {
  std::int64_t ns;
  Eigen::Isometry3d X;
};

// The message's header stamp in ns, or `fallback` (the receive time) where
// it has none, it is zero, or the map asks for receive times.
std::int64_t stampOf(const RosValue* header, std::int64_t fallback, const TopicMap& map) {
  if (map.time == "receive" || !header) return fallback;
  const RosValue& stamp = (*header)["stamp"];
  const auto sec = static_cast<std::int64_t>(stamp["sec"].asNumber());
  const auto nsec = static_cast<std::int64_t>(stamp["nanosec"].asNumber());
  if (sec == 0 && nsec == 0) return fallback;
  return sec * 1000000000 + nsec;
}

Eigen::Isometry3d isometry(const RosValue& position, const RosValue& orientation) {
  Eigen::Quaterniond q(orientation["w"].asNumber(), orientation["x"].asNumber(), orientation["y"].asNumber(),
                       orientation["z"].asNumber());
  if (!(q.norm() > 0)) throw ros::RosError("a zero quaternion");
  q.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Eigen::Vector3d(position["x"].asNumber(), position["y"].asNumber(), position["z"].asNumber());
  return X;
}

// The role a topic plays in the map, for messages and metadata.
struct Role {
  std::string key;  // "robot_state", "headset", "controller_left", "glove_right", "gloves"
  const PoseTopic* pose = nullptr;
  int side = -1;  // 0 left, 1 right; -1 from each message (gloves) or none
};

// The pose samples a message gives for `pose` (one for PoseStamped /
// TransformStamped, the matching transforms of a TFMessage).
void poseSamples(const RosValue& msg, const std::string& type, const PoseTopic& pose, std::int64_t received,
                 const TopicMap& map, std::vector<StampedPose>& out) {
  if (type == "geometry_msgs/PoseStamped") {
    const RosValue& p = msg["pose"];
    out.push_back({stampOf(msg.find("header"), received, map), isometry(p["position"], p["orientation"])});
  } else if (type == "geometry_msgs/TransformStamped" || type == "tf2_msgs/TFMessage") {
    auto take = [&](const RosValue& tf) {
      if (!pose.child_frame.empty() && tf["child_frame_id"].asText() != pose.child_frame) return;
      if (!pose.frame.empty() && tf["header"]["frame_id"].asText() != pose.frame) return;
      const RosValue& x = tf["transform"];
      out.push_back({stampOf(tf.find("header"), received, map), isometry(x["translation"], x["rotation"])});
    };
    if (type == "tf2_msgs/TFMessage")
      for (const RosValue& tf : msg["transforms"].asArray()) take(tf);
    else
      take(msg);
  } else {
    throw ros::RosError("a pose comes from geometry_msgs/msg/PoseStamped, TransformStamped or tf2_msgs/msg/TFMessage, "
                        "not " + type);
  }
}

// The pose of `samples` at `ns`: interpolated between its neighbours
// (slerp), held beyond its ends.
Eigen::Isometry3d poseAt(const std::vector<StampedPose>& samples, std::int64_t ns) {
  const auto after = std::lower_bound(samples.begin(), samples.end(), ns,
                                      [](const StampedPose& s, std::int64_t t) { return s.ns < t; });
  if (after == samples.begin()) return after->X;
  if (after == samples.end()) return samples.back().X;
  const auto before = after - 1;
  if (after->ns == ns || after->ns == before->ns) return after->X;
  const double a = static_cast<double>(ns - before->ns) / static_cast<double>(after->ns - before->ns);
  const Eigen::Quaterniond q = Eigen::Quaterniond(before->X.linear()).slerp(a, Eigen::Quaterniond(after->X.linear()));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = (1 - a) * before->X.translation() + a * after->X.translation();
  return X;
}



// One import: the map's roles, the types, the decoded samples (times in
// ns), then the log.
class BagImport {
 public:
  BagImport(const std::string& path, const RosBag& bag, TopicMap map)
      : path_(path), bag_(bag), map_(std::move(map)),
        map_name_(map_.file.empty() ? std::string("the default topic map") : map_.file) {}

  void assignRoles();
  void loadTypes();
  void decode();
  TeleopLog build(const Warnings& warn);

 private:
  std::string bagTopics() const {
    std::vector<std::string> names;
    for (const BagTopic& t : bag_.topics()) names.push_back(t.name + " (" + t.type + ")");
    return listNames(names, 40);
  }
  void want(const std::string& topic, Role role);
  void robotState(const RosValue& msg, std::int64_t received);
  void glove(const Role& role, const std::string& type, const RosValue& msg, std::int64_t received);
  void state(TeleopLog& log) const;

  const std::string& path_;
  const RosBag& bag_;
  const TopicMap map_;
  const std::string map_name_;
  std::map<std::string, Role> roles_;                        // by topic
  std::vector<std::pair<Role, const PoseTopic*>> pose_roles_;  // pose roles may share a TF topic
  ros::RosTypeRegistry types_;
  std::vector<int> wanted_;
  // Decoded: ns, values.
  std::vector<std::pair<std::int64_t, std::vector<double>>> robot_;  // positions in robot_names_ order
  std::vector<std::string> robot_names_;
  std::size_t robot_skipped_ = 0, decoded_ = 0;
  std::map<std::string, std::vector<StampedPose>> poses_;  // by role key
  std::array<std::vector<std::pair<std::int64_t, retarget::GloveValues>>, 2> gloves_;
};

// Which topic plays which role; every topic the map names must be there.
void BagImport::want(const std::string& topic, Role role) {
  if (topic.empty()) return;
  if (!bag_.topic(topic))
    throw LogError(path_, 0, map_name_ + ": " + role.key + " names topic '" + topic +
                                 "', which the bag does not hold; its topics: " + bagTopics());
  if (roles_.count(topic) && !(role.pose && roles_[topic].pose))
    throw LogError(path_, 0, map_name_ + ": topic '" + topic + "' is given two roles (" + roles_[topic].key + ", " +
                                 role.key + ")");
  if (!roles_.count(topic)) roles_[topic] = role;
}

void BagImport::assignRoles() {
  want(map_.robot_state, Role{"robot_state"});
  if (map_.headset) pose_roles_.push_back({Role{"headset", &*map_.headset, -1}, &*map_.headset});
  for (int s = 0; s < 2; ++s)
    if (map_.controller[s])
      pose_roles_.push_back({Role{s == 0 ? "controller_left" : "controller_right", &*map_.controller[s], s},
                             &*map_.controller[s]});
  for (const auto& [role, pose] : pose_roles_) want(pose->topic, role);
  for (int s = 0; s < 2; ++s) want(map_.glove[s], Role{s == 0 ? "glove_left" : "glove_right", nullptr, s});
  for (const std::string& g : map_.gloves) want(g, Role{"gloves", nullptr, -1});
  if (roles_.empty())
    throw LogError(path_, 0, map_name_ + " maps no topic of this bag to a stream; give --topic-map FILE "
                             "(docs/log-format.md, \"ROS 2 bags\"). The bag's topics: " + bagTopics());
}

// The bag's own definitions first, the built-in ones otherwise.
void BagImport::loadTypes() {
  for (std::size_t i = 0; i < bag_.topics().size(); ++i) {
    const BagTopic& t = bag_.topics()[i];
    if (!roles_.count(t.name)) continue;
    wanted_.push_back(static_cast<int>(i));
    if (t.serialization != "cdr")
      throw LogError(path_, 0, "topic '" + t.name + "' is serialised as '" + t.serialization + "', not CDR");
    if (t.definition_encoding == "ros2msg" && !t.definition.empty()) {
      try {
        types_.addDefinition(t.type, t.definition);
      } catch (const std::exception& e) {
        throw LogError(path_, 0, "topic '" + t.name + "': its embedded definition: " + e.what());
      }
    } else if (!types_.has(t.type)) {
      throw LogError(path_, 0, "topic '" + t.name + "' is of type " + t.type + ", which the bag does not define (" +
                                   (t.definition_encoding.empty() ? "no definition" : t.definition_encoding) +
                                   ") and which is not built in");
    }
  }
}

void BagImport::robotState(const RosValue& msg, std::int64_t received) {
  const auto& names = msg["name"].asArray();
  const auto& position = msg["position"].asArray();
  if (position.size() != names.size()) {
    ++robot_skipped_;
    return;
  }
  if (robot_names_.empty())
    for (const RosValue& n : names) robot_names_.push_back(n.asText());
  std::vector<double> q(robot_names_.size(), std::numeric_limits<double>::quiet_NaN());
  std::size_t found = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto at = std::find(robot_names_.begin(), robot_names_.end(), names[i].asText());
    if (at == robot_names_.end()) continue;
    q[static_cast<std::size_t>(at - robot_names_.begin())] = position[i].asNumber();
    ++found;
  }
  if (found != robot_names_.size() || names.size() != robot_names_.size()) {
    ++robot_skipped_;
    return;
  }
  robot_.emplace_back(stampOf(msg.find("header"), received, map_), std::move(q));
}

void BagImport::glove(const Role& role, const std::string& type, const RosValue& msg, std::int64_t received) {
  if (type == "manus_ros2_msgs/ManusGlove") {
    const std::string side = lower(msg["side"].asText());
    const int s = side.rfind('l', 0) == 0 ? 0 : side.rfind('r', 0) == 0 ? 1 : -1;
    if (s < 0) throw ros::RosError("side '" + msg["side"].asText() + "' is neither left nor right");
    if (role.side >= 0 && role.side != s)
      throw ros::RosError("the map gives it as " + role.key + ", the message says side '" + msg["side"].asText() + "'");
    std::vector<std::pair<std::string, double>> named;
    for (const RosValue& e : msg["ergonomics"].asArray()) named.emplace_back(e["type"].asText(), e["value"].asNumber());
    gloves_[s].emplace_back(stampOf(msg.find("header"), received, map_), retarget::gloveFromNamed(named));
  } else if (type == "std_msgs/Float64MultiArray" || type == "std_msgs/Float32MultiArray") {
    std::vector<double> v;
    for (const RosValue& x : msg["data"].asArray())
      v.push_back(map_.glove_units == "rad" ? x.asNumber() * 180 / kPi : x.asNumber());
    gloves_[role.side].emplace_back(received, retarget::gloveFromValues(v));
  } else {
    throw ros::RosError("a glove comes from std_msgs/msg/Float64MultiArray, Float32MultiArray or "
                        "manus_ros2_msgs/msg/ManusGlove, not " + type);
  }
}

void BagImport::decode() {
  bag_.messages(wanted_, [&](const BagTopic& topic, std::int64_t received, std::string_view data) {
    const Role& role = roles_.at(topic.name);
    const std::string type = ros::canonicalTypeName(topic.type);
    try {
      const RosValue msg = types_.decode(type, data);
      ++decoded_;
      if (role.key == "robot_state") {
        robotState(msg, received);
      } else if (role.pose) {
        for (const auto& [r, pose] : pose_roles_)
          if (pose->topic == topic.name) poseSamples(msg, type, *pose, received, map_, poses_[r.key]);
      } else {
        glove(role, type, msg, received);
      }
    } catch (const std::exception& e) {
      throw LogError(path_, 0, "topic '" + topic.name + "' (" + role.key + ") message at " +
                                   std::to_string(received) + " ns: " + e.what());
    }
  });
}

TeleopLog BagImport::build(const Warnings& warn) {
  // Times from the earliest sample of any stream.
  std::int64_t t0 = std::numeric_limits<std::int64_t>::max();
  for (const auto& r : robot_) t0 = std::min(t0, r.first);
  for (const auto& [key, samples] : poses_)
    for (const StampedPose& p : samples) t0 = std::min(t0, p.ns);
  for (const auto& g : gloves_)
    for (const auto& x : g) t0 = std::min(t0, x.first);
  if (t0 == std::numeric_limits<std::int64_t>::max())
    throw LogError(path_, 0, "the mapped topics hold no message (" + map_name_ + ")");
  auto seconds = [t0](std::int64_t ns) { return static_cast<double>(ns - t0) * 1e-9; };
  auto byTime = [](auto& v) {
    std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.ns < b.ns; });
  };

  TeleopLog log;
  log.file = path_;
  log.meta.source = "rosbag2";
  log.meta.xr_convention = "openxr";
  log.meta.extra["rosbag2.storage"] = bag_.storage();
  if (!map_.file.empty()) log.meta.extra["rosbag2.topic_map"] = map_.file;
  for (const auto& [topic, role] : roles_)
    log.meta.extra["rosbag2.topic." + role.key] += (log.meta.extra["rosbag2.topic." + role.key].empty() ? "" : " ") + topic;

  for (auto& [key, samples] : poses_) byTime(samples);
  std::vector<StampedPose> headset;
  if (poses_.count("headset")) headset = poses_.at("headset");
  for (const StampedPose& h : headset) log.headset.push_back(poseSample(seconds(h.ns), toOpenXr(h.X, map_.convention)));
  for (int s = 0; s < 2; ++s) {
    const std::string key = s == 0 ? "controller_left" : "controller_right";
    if (!poses_.count(key)) continue;
    if (map_.controllers_relative_to == "world" && headset.empty())
      throw LogError(path_, 0, map_name_ + ": controllers_relative_to: world needs a headset topic");
    for (const StampedPose& c : poses_.at(key)) {
      const Eigen::Isometry3d X_HC =
          map_.controllers_relative_to == "world" ? Eigen::Isometry3d(poseAt(headset, c.ns).inverse() * c.X) : c.X;
      log.controller[s].push_back(poseSample(seconds(c.ns), toOpenXr(X_HC, map_.convention)));
    }
  }
  for (int s = 0; s < 2; ++s) {
    std::stable_sort(gloves_[s].begin(), gloves_[s].end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [ns, values] : gloves_[s]) log.glove[s].push_back({seconds(ns), values});
  }
  std::stable_sort(robot_.begin(), robot_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  log.robot_state.names = robot_names_;
  for (auto& [ns, q] : robot_) log.robot_state.samples.push_back({seconds(ns), std::move(q)});
  if (robot_skipped_)
    warn.add("robot_state: " + std::to_string(robot_skipped_) + " JointState message(s) skipped: their names differ "
             "from the first message's (" + listNames(robot_names_, 8) + ") or they hold no position for each name");

  // The rate of the stream with the most samples.
  std::vector<double> times;
  auto consider = [&times](const auto& samples) {
    if (samples.size() <= times.size()) return;
    times.clear();
    for (const auto& x : samples) times.push_back(x.t);
  };
  for (int s = 0; s < 2; ++s) {
    consider(log.glove[s]);
    consider(log.controller[s]);
  }
  consider(log.headset);
  consider(log.robot_state.samples);
  log.meta.extra["rate_hz"] = number(medianRate(times));
  log.meta.extra["import.messages"] = std::to_string(decoded_);
  state(log);
  return log;
}

// What the import assumed, in the log's metadata.
void BagImport::state(TeleopLog& log) const {
  stateAssumption(log, "frames",
                  map_.controllers_relative_to == "world"
                      ? "controller poses are in the world frame of the headset's; made relative to the headset "
                        "interpolated at each controller sample"
                      : "controller poses are relative to the headset (controllers_relative_to: headset)");
  stateAssumption(log, "conventions",
                  "poses in " + std::string(map_.convention == "ros"     ? "ROS REP 103 (x forward, y left, z up)"
                                            : map_.convention == "unity" ? "Unity (left-handed, y up, z forward)"
                                                                        : "OpenXR") +
                      " axes, turned into OpenXR's");
  stateAssumption(log, "time", map_.time == "header"
                                   ? "t from each message's header stamp (the receive time where it has none), "
                                     "from the earliest sample"
                                   : "t from each message's receive time, from the earliest sample");
  stateAssumption(log, "units", "positions in m; robot joints in rad (revolute) or m (prismatic); array gloves in " +
                                    map_.glove_units + (map_.glove_units == "rad" ? " (converted to deg)" : ""));
}

}  // namespace

TeleopLog importRosbag2(const std::string& path, const ImportOptions& options, const Warnings& warn) {
  std::unique_ptr<RosBag> opened;
  try {
    opened = std::make_unique<RosBag>(path);
  } catch (const LogError&) {
    throw;
  } catch (const std::exception& e) {
    throw LogError(path, 0, e.what());
  }
  BagImport import(path, *opened, options.topic_map.empty() ? defaultTopicMap(*opened) : readTopicMap(options.topic_map));
  import.assignRoles();
  import.loadTypes();
  import.decode();
  return import.build(warn);
}

}  // namespace egotwin::replay::importers
