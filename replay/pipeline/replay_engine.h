// The replay: a teleop log, frame by frame, through the hand maps and the
// arm IK into the Bullet twin under PD control.
//
// Ports: in  a Timeline (the log on one clock), a RobotModel, hand maps per
//            side, a WristCalibration;
//        out per frame: joint targets and achieved q, wrist targets and
//            achieved poses in the head frame, IK residuals, clamps,
//            actions; a summary with counts and statistics.
// Called by `egotwin replay`, the audit (kinematic targets) and the server.
//
// Each frame goes through the one teleop step (teleop_step.h): a side's hand
// follows its glove stream, else its keypoint stream, whichever the map
// reads; its arm follows its controller stream, else holds the posture.
// Invalid frames of a stream (gaps, before its start) hold the last targets
// and are counted. Each arm starts at a cold solve of its first controller
// sample. Deterministic: the same log gives the same frames.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "replay/log/timeline.h"
#include "replay/pipeline/teleop_step.h"
#include "twin/pose_repair.h"
#include "retarget/arm_ik.h"
#include "retarget/hand_map.h"
#include "retarget/wrist_pose.h"
#include "twin/robot_model.h"

namespace egotwin::replay {

struct ReplayOptions {
  bool physics = true;           // Bullet PD at physics_hz; false: achieved = targets (kinematic)
  double physics_hz = 1000;      // Hz
  bool hand_self_contact = true;  // hand links collide with each other in the Bullet world
  bool bullet_hand_contact = false;  // twin::WorldOptions::bullet_hand_contact: as Bullet's contact rows
  double arm_velocity_scale = 1.0;  // of the URDF velocity limits, for the IK's step limit
  // The Bullet solver's sweeps per step, at most, and the squared residual
  // that ends them early (twin::WorldOptions, docs/physics.md).
  int solver_iterations = 100;
  double solver_residual = 1e-8;
  bool limit_rows = true;  // twin::WorldOptions::limit_rows
  bool motor_rows = false;  // twin::WorldOptions::motor_rows: PD as Bullet motor rows (slower)
  // Set: each frame's hand targets are repaired (twin/pose_repair.h) before
  // the twin follows them.
  std::optional<twin::PoseRepairOptions> repair;
};

// Per side, what one frame did: the teleop step's report and the wrist
// the twin reached.
struct SideFrame : SideStep {
  // The wrist in the head frame after IK (the step's target where the arm
  // held) and as the twin reached it.
  Eigen::Isometry3d X_HeadWrist_achieved = Eigen::Isometry3d::Identity();
};

struct ReplayFrame {
  std::size_t index = 0;
  twin::PoseRepairResult repair;  // with ReplayOptions::repair: what repairing this frame's targets took
  double t = 0;  // s
  std::string subtask;
  Eigen::VectorXd q_target;    // rad, (nq)
  Eigen::VectorXd q_achieved;  // rad, (nq)
  std::array<SideFrame, 2> side;  // [left, right]
};

class Replay {
 public:
  // maps[side] may be null: that hand holds its open pose. Throws as
  // makeTeleopRig does.
  Replay(std::shared_ptr<const twin::RobotModel> model, std::array<std::shared_ptr<const retarget::HandMap>, 2> maps,
         retarget::WristCalibration calibration, ReplayOptions options = {});
  ~Replay();

  // Runs every frame of the timeline from the posture; `on_frame` sees
  // each (then it is gone).
  void run(const Timeline& timeline, const std::function<void(const ReplayFrame&)>& on_frame);

  const TeleopRig& rig() const { return *rig_; }
  const twin::RobotModel& model() const { return *rig_->model; }
  const ReplayOptions& options() const { return options_; }
  const retarget::HandMap* map(twin::HandSide side) const { return rig_->map(side); }
  const retarget::ArmIk& arm(twin::HandSide side) const { return rig_->arm(side); }
  const Eigen::VectorXd& posture() const { return rig_->posture; }

 private:
  std::shared_ptr<const TeleopRig> rig_;
  ReplayOptions options_;
};

// The hand map a robot uses by default for an input: manus_dg5f_egopi on a
// DG-5F, manus_inspire on an Inspire, hamer_dg5f_egopi for keypoints on a
// DG-5F: the first preset, in that order, that binds to the robot's hand
// and reads that input. Throws naming the presets tried.
std::string defaultHandMap(const twin::RobotModel& model, retarget::HandMapInput input, const std::string& maps_dir);

}  // namespace egotwin::replay
