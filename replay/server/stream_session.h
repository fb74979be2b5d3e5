// A live teleop stream: one operator's glove and controller samples, one at
// a time, to robot joint targets and self-collision warnings.
//
// Ports: in  a StreamSample (20 Manus values per glove or 21 hand
//            keypoints, controller poses in the headset frame, robot axes,
//            m), a StreamRig (the teleop rig, the collision audit) shared
//            between sessions;
//        out StreamTargets: arm and hand joint targets, IK residuals, the
//            clamped joints, the colliding link pairs.
// Called by the server's /v1/stream WebSocket (replay/server/stream_socket.cc) and the
// stream benchmark.
//
// Each sample goes through the replay's own teleop step
// (replay/pipeline/teleop_step.h), optionally smoothed, then through the
// CollisionAudit on the targets. The first controller sample of a side is
// solved cold.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "replay/pipeline/teleop_step.h"
#include "retarget/arm_ik.h"
#include "retarget/hand_map.h"
#include "retarget/one_euro.h"
#include "retarget/wrist_pose.h"
#include "twin/collision_audit.h"
#include "twin/pose_repair.h"
#include "twin/kinematics.h"
#include "twin/robot_model.h"

namespace egotwin::replay {

// What a stream needs that never changes: built once per robot and mapping
// and shared, read-only, by every session on them.
struct StreamRig {
  std::shared_ptr<const TeleopRig> teleop;
  std::shared_ptr<const twin::RobotModel> model;  // teleop->model
  std::string mapping;  // the hand map's name
  std::shared_ptr<const twin::CollisionAudit> audit;
};

// Loads the robot (a preset or config), the map (a preset or file; empty:
// the robot's glove map) and the calibration (empty: the shipped one).
std::shared_ptr<const StreamRig> buildStreamRig(const std::string& robot, const std::string& mapping,
                                                const std::string& calibration = "");

struct StreamSample {
  double t = 0;  // s, the client's clock
  std::array<std::optional<std::array<double, 20>>, 2> glove;  // Manus ergonomics (deg), per side
  std::array<std::optional<twin::HandKeypoints>, 2> keypoints;  // 21 hand keypoints (m), per side
  std::array<std::optional<Eigen::Isometry3d>, 2> controller;  // X_HeadsetController, per side
};

// Parses a {"type": "sample", ...} message; throws std::invalid_argument
// naming the field and what was expected.
StreamSample parseStreamSample(const nlohmann::json& message);

struct StreamTargets {
  double t = 0;
  Eigen::VectorXd q;  // rad, (nq): the whole robot's targets
  std::array<retarget::TrackResult, 2> ik;
  std::array<bool, 2> arm_tracked{};  // the side had a controller pose
  std::vector<std::string> clamped;   // hand joints clamped to a limit this sample
  std::vector<std::string> refused;   // per side, why a glove sample was refused
  std::vector<twin::LinkPairDistance> collisions;  // overlapping pairs (distance < 0)
  twin::PoseRepairResult repair;                  // with repair on: what it took this sample
};

class StreamSession {
 public:
  explicit StreamSession(std::shared_ptr<const StreamRig> rig);
  const StreamRig& rig() const { return *rig_; }

  // Smooths every target (arm and hand coordinates) with a One-Euro filter
  // before the collision check, or not (nullopt, the default).
  void setFilter(const std::optional<retarget::OneEuroOptions>& options);
  // Repairs each sample's hand targets (twin/pose_repair.h, after the
  // filter) before the collision check and the answer, or not (the default).
  void setRepair(const std::optional<twin::PoseRepairOptions>& options);
  bool repairing() const { return repair_ != nullptr; }

  // One sample to targets; sides without data hold their last targets.
  const StreamTargets& step(const StreamSample& sample);
  const StreamTargets& last() const { return out_; }

  // Joint names: each arm's chain and each hand map's outputs.
  nlohmann::json jointNames() const;
  // The arm and hand parts of `targets` as {"arm_q": {...}, "hand_q": {...}}.
  nlohmann::json targetsJson(const StreamTargets& targets) const;

 private:
  std::shared_ptr<const StreamRig> rig_;
  TeleopStep teleop_;
  twin::KinematicsData data_;
  twin::CollisionCache cache_;
  double last_t_ = -1;
  std::optional<retarget::OneEuroFilter> filter_;
  std::unique_ptr<twin::PoseRepair> repair_;
  Eigen::VectorXd repaired_last_;
  StreamTargets out_;
};

}  // namespace egotwin::replay
