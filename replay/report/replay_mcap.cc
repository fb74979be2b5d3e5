#include "replay/report/replay_mcap.h"

#include <charconv>
#include <cmath>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "twin/urdf_writer.h"

namespace egotwin::replay {

namespace {

using nlohmann::json;

// The message shapes, as JSON schemas: Foxglove's own (foxglove.FrameTransforms,
// https://docs.foxglove.dev/docs/visualization/message-schemas/frame-transforms)
// and the ROS messages its panels know by name (std_msgs/String,
// sensor_msgs/JointState), their fields as JSON carries them.
const json kTime = {{"type", "object"},
                    {"properties", {{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}}}}}};
const json kVector3 = {{"type", "object"},
                       {"properties", {{"x", {{"type", "number"}}}, {"y", {{"type", "number"}}}, {"z", {{"type", "number"}}}}}};

json frameTransformsSchema() {
  json quaternion = kVector3;
  quaternion["properties"]["w"] = {{"type", "number"}};
  const json transform = {{"type", "object"},
                          {"properties",
                           {{"timestamp", kTime},
                            {"parent_frame_id", {{"type", "string"}}},
                            {"child_frame_id", {{"type", "string"}}},
                            {"translation", kVector3},
                            {"rotation", quaternion}}}};
  return {{"title", "foxglove.FrameTransforms"},
          {"type", "object"},
          {"properties", {{"transforms", {{"type", "array"}, {"items", transform}}}}}};
}

json jointStateSchema() {
  const json numbers = {{"type", "array"}, {"items", {{"type", "number"}}}};
  return {{"title", "sensor_msgs/JointState"},
          {"type", "object"},
          {"properties",
           {{"header",
             {{"type", "object"}, {"properties", {{"stamp", kTime}, {"frame_id", {{"type", "string"}}}}}}},
            {"name", {{"type", "array"}, {"items", {{"type", "string"}}}}},
            {"position", numbers},
            {"velocity", numbers},
            {"effort", numbers}}}};
}

std::uint64_t nanoseconds(double t) { return t > 0 ? static_cast<std::uint64_t>(std::llround(t * 1e9)) : 0; }

// The per-frame messages are written by hand, not through a JSON tree:
// they are most of the file and of its cost. Numbers in their shortest
// round-trip form (std::to_chars), as nlohmann::json prints them.
void number(std::string& s, double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  s.append(b, r.ptr);
}
void integer(std::string& s, std::uint64_t v) {
  char b[24];
  const auto r = std::to_chars(b, b + sizeof b, v);
  s.append(b, r.ptr);
}
void stamp(std::string& s, std::uint64_t ns) {
  s += "{\"sec\":";
  integer(s, ns / 1000000000ull);
  s += ",\"nsec\":";
  integer(s, ns % 1000000000ull);
  s += '}';
}
// Frame and joint names are the model's (letters, digits, _ - .), escaped
// all the same.
void quoted(std::string& s, const std::string& text) { s += json(text).dump(); }

void transform(std::string& s, std::uint64_t ns, const std::string& parent, const std::string& child,
               const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d p = X.translation();
  s += "{\"timestamp\":";
  stamp(s, ns);
  s += ",\"parent_frame_id\":";
  quoted(s, parent);
  s += ",\"child_frame_id\":";
  quoted(s, child);
  s += ",\"translation\":{\"x\":";
  number(s, p.x());
  s += ",\"y\":";
  number(s, p.y());
  s += ",\"z\":";
  number(s, p.z());
  s += "},\"rotation\":{\"x\":";
  number(s, q.x());
  s += ",\"y\":";
  number(s, q.y());
  s += ",\"z\":";
  number(s, q.z());
  s += ",\"w\":";
  number(s, q.w());
  s += "}}";
}

}  // namespace

ReplayMcap::ReplayMcap(const std::string& path, std::shared_ptr<const twin::RobotModel> model)
    : model_(std::move(model)), mcap_(path), data_(*model_) {
  const std::uint16_t string_schema = mcap_.addSchema(
      "std_msgs/String", "jsonschema",
      json({{"title", "std_msgs/String"}, {"type", "object"}, {"properties", {{"data", {{"type", "string"}}}}}})
          .dump());
  const std::uint16_t tf_schema = mcap_.addSchema("foxglove.FrameTransforms", "jsonschema", frameTransformsSchema().dump());
  const std::uint16_t joint_schema = mcap_.addSchema("sensor_msgs/JointState", "jsonschema", jointStateSchema().dump());
  description_ = mcap_.addChannel("/robot_description", string_schema, "json");
  tf_ = mcap_.addChannel("/tf", tf_schema, "json");
  states_ = mcap_.addChannel("/joint_states", joint_schema, "json");
  targets_ = mcap_.addChannel("/joint_targets", joint_schema, "json");
}

void ReplayMcap::add(const ReplayFrame& f) {
  const twin::RobotModel& m = *model_;
  const std::uint64_t ns = nanoseconds(f.t);
  if (!described_) {
    mcap_.write(description_, ns, json({{"data", twin::writeUrdf(m)}}).dump());
    described_ = true;
    names_ = "[";
    for (int c = 0; c < m.nq; ++c) {
      if (c) names_ += ',';
      quoted(names_, m.joint_name[m.q_joint[c]]);
    }
    names_ += ']';
  }
  twin::forwardKinematics(m, f.q_achieved, data_);
  buffer_.clear();
  buffer_ += "{\"transforms\":[";
  transform(buffer_, ns, "world", m.link_name[0], data_.X_WL[0]);
  for (std::size_t l = 1; l < m.link_name.size(); ++l) {
    const int p = m.link_parent[l];
    buffer_ += ',';
    transform(buffer_, ns, m.link_name[p], m.link_name[l], data_.X_WL[p].inverse() * data_.X_WL[l]);
  }
  buffer_ += "]}";
  mcap_.write(tf_, ns, buffer_);
  auto joints = [&](std::uint16_t channel, const Eigen::VectorXd& q) {
    buffer_.clear();
    buffer_ += "{\"header\":{\"stamp\":";
    stamp(buffer_, ns);
    buffer_ += ",\"frame_id\":\"\"},\"name\":";
    buffer_ += names_;
    buffer_ += ",\"position\":[";
    for (int c = 0; c < q.size(); ++c) {
      if (c) buffer_ += ',';
      number(buffer_, q[c]);
    }
    buffer_ += "],\"velocity\":[],\"effort\":[]}";
    mcap_.write(channel, ns, buffer_);
  };
  joints(states_, f.q_achieved);
  joints(targets_, f.q_target);
}

std::uint16_t ReplayMcap::channel(const std::string& topic, const std::string& schema_name, const json& schema) {
  auto it = schemas_.find(schema_name);
  if (it == schemas_.end()) it = schemas_.emplace(schema_name, mcap_.addSchema(schema_name, "jsonschema", schema.dump())).first;
  return mcap_.addChannel(topic, it->second, "json");
}

void ReplayMcap::write(std::uint16_t channel, double t, const std::string& json) {
  mcap_.write(channel, nanoseconds(t), json);
}

void ReplayMcap::close() { mcap_.close(); }

}  // namespace egotwin::replay
