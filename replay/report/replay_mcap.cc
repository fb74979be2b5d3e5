#include "replay/report/replay_mcap.h"

#include "replay/report/foxglove_messages.h"

namespace egotwin::replay {

namespace fg = foxglove;

ReplayMcap::ReplayMcap(const std::string& path, std::shared_ptr<const twin::RobotModel> model)
    : model_(std::move(model)), mcap_(path), data_(*model_) {
  const std::uint16_t string_schema = mcap_.addSchema("std_msgs/String", "jsonschema", fg::stringSchema().dump());
  const std::uint16_t tf_schema =
      mcap_.addSchema("foxglove.FrameTransforms", "jsonschema", fg::frameTransformsSchema().dump());
  const std::uint16_t joint_schema = mcap_.addSchema("sensor_msgs/JointState", "jsonschema", fg::jointStateSchema().dump());
  description_ = mcap_.addChannel("/robot_description", string_schema, "json");
  tf_ = mcap_.addChannel("/tf", tf_schema, "json");
  states_ = mcap_.addChannel("/joint_states", joint_schema, "json");
  targets_ = mcap_.addChannel("/joint_targets", joint_schema, "json");
}

void ReplayMcap::add(const ReplayFrame& f) {
  const twin::RobotModel& m = *model_;
  const std::uint64_t ns = fg::nanoseconds(f.t);
  if (!described_) {
    mcap_.write(description_, ns, fg::robotDescription(m));
    described_ = true;
    names_ = fg::jointNames(m);
  }
  twin::forwardKinematics(m, f.q_achieved, data_);
  buffer_.clear();
  fg::appendFrameTransforms(buffer_, m, data_, ns);
  mcap_.write(tf_, ns, buffer_);
  buffer_.clear();
  fg::appendJointState(buffer_, names_, f.q_achieved, ns);
  mcap_.write(states_, ns, buffer_);
  buffer_.clear();
  fg::appendJointState(buffer_, names_, f.q_target, ns);
  mcap_.write(targets_, ns, buffer_);
}

std::uint16_t ReplayMcap::channel(const std::string& topic, const std::string& schema_name,
                                  const nlohmann::json& schema) {
  auto it = schemas_.find(schema_name);
  if (it == schemas_.end()) it = schemas_.emplace(schema_name, mcap_.addSchema(schema_name, "jsonschema", schema.dump())).first;
  return mcap_.addChannel(topic, it->second, "json");
}

void ReplayMcap::write(std::uint16_t channel, double t, const std::string& json) {
  mcap_.write(channel, fg::nanoseconds(t), json);
}

void ReplayMcap::close() { mcap_.close(); }

}  // namespace egotwin::replay
