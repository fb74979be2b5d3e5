#include "replay/report/replay_mcap.h"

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

json stamp(std::uint64_t ns) { return {{"sec", ns / 1000000000ull}, {"nsec", ns % 1000000000ull}}; }

std::uint64_t nanoseconds(double t) { return t > 0 ? static_cast<std::uint64_t>(std::llround(t * 1e9)) : 0; }

json transformJson(std::uint64_t ns, const std::string& parent, const std::string& child, const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d p = X.translation();
  return {{"timestamp", stamp(ns)},
          {"parent_frame_id", parent},
          {"child_frame_id", child},
          {"translation", {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}},
          {"rotation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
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
  }
  twin::forwardKinematics(m, f.q_achieved, data_);
  json transforms = json::array();
  transforms.push_back(transformJson(ns, "world", m.link_name[0], data_.X_WL[0]));
  for (std::size_t l = 1; l < m.link_name.size(); ++l) {
    const int p = m.link_parent[l];
    transforms.push_back(transformJson(ns, m.link_name[p], m.link_name[l], data_.X_WL[p].inverse() * data_.X_WL[l]));
  }
  mcap_.write(tf_, ns, json({{"transforms", transforms}}).dump());
  std::vector<std::string> names(m.nq);
  for (int c = 0; c < m.nq; ++c) names[c] = m.joint_name[m.q_joint[c]];
  auto joints = [&](const Eigen::VectorXd& q) {
    return json({{"header", {{"stamp", stamp(ns)}, {"frame_id", ""}}},
                 {"name", names},
                 {"position", std::vector<double>(q.data(), q.data() + q.size())},
                 {"velocity", json::array()},
                 {"effort", json::array()}})
        .dump();
  };
  mcap_.write(states_, ns, joints(f.q_achieved));
  mcap_.write(targets_, ns, joints(f.q_target));
}

void ReplayMcap::close() { mcap_.close(); }

}  // namespace egotwin::replay
