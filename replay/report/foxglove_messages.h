// The JSON messages Foxglove draws without plugins, and their JSON schemas,
// shared by the MCAP files (replay_mcap.h, audit_mcap.h, the render's) and
// the live Foxglove WebSocket (replay/server/foxglove_live.h):
//   foxglove.FrameTransforms  every link in its parent, the root in "world"
//   sensor_msgs/JointState    names and positions
//   std_msgs/String           the robot description
//   foxglove.SceneUpdate      contacts as red spheres sized by depth
//   foxglove.CompressedImage  JPEG bytes, base64 in JSON
// Schemas as Foxglove documents them
// (https://docs.foxglove.dev/docs/visualization/message-schemas/). The
// per-frame messages are written by hand, with shortest round-trip numbers
// (std::to_chars, as nlohmann::json prints them): they are most of a run's
// bytes and time.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "twin/kinematics.h"
#include "twin/self_collision.h"

namespace egotwin::replay::foxglove {

nlohmann::json frameTransformsSchema();
nlohmann::json jointStateSchema();
nlohmann::json stringSchema();
nlohmann::json sceneUpdateSchema();
nlohmann::json compressedImageSchema();

// ns from s (0 for negative times).
std::uint64_t nanoseconds(double t);

// The pieces every message is written from: a number in its shortest
// round-trip form, and a time as {"sec", "nsec"}.
void appendNumber(std::string& out, double v);
void appendStamp(std::string& out, std::uint64_t ns);

// {"transforms": [...]} of `data` (forward kinematics already run).
void appendFrameTransforms(std::string& out, const twin::RobotModel& model, const twin::KinematicsData& data,
                           std::uint64_t ns);
// The model's coordinates' joint names as a JSON array, for jointState.
std::string jointNames(const twin::RobotModel& model);
void appendJointState(std::string& out, const std::string& names, const Eigen::VectorXd& q, std::uint64_t ns);
// One entity "contacts" in `frame_id`: a red sphere at each overlapping
// pair (distance < 0) between its nearest points, its diameter the depth
// (at least 2 mm). Returns the number of spheres.
std::size_t appendContacts(std::string& out, const std::string& frame_id,
                           const std::vector<twin::LinkPairDistance>& pairs, std::uint64_t ns);
std::string compressedImage(const std::string& frame_id, const std::string& jpeg, std::uint64_t ns);
std::string robotDescription(const twin::RobotModel& model);

}  // namespace egotwin::replay::foxglove
