#include "replay/pipeline/replay_engine.h"

#include "twin/collision_audit.h"

#include <stdexcept>

#include "retarget/dg5f_angles.h"
#include "retarget/keypoint_angles.h"
#include "twin/bullet_world.h"
#include "twin/errors.h"
#include "twin/kinematics.h"

namespace egotwin::replay {

using twin::HandSide;

namespace {

// The controller pose of a side's valid sample, as the step takes it.
Eigen::Isometry3d controllerPose(const TimelineFrame& tf, int s) {
  Eigen::Isometry3d X_HeadsetController = Eigen::Isometry3d::Identity();
  X_HeadsetController.linear() = tf.controller_q[s].normalized().toRotationMatrix();
  X_HeadsetController.translation() = tf.controller_p[s];
  return X_HeadsetController;
}

// The frame's inputs for the teleop step, pointing into tf and controllers.
TeleopInput teleopInput(const TimelineFrame& tf, std::array<Eigen::Isometry3d, 2>& controllers) {
  TeleopInput in;
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    const int s = TeleopLog::index(side);
    if (tf.isValid(gloveStream(side))) in[s].glove = &tf.glove[s];
    if (tf.isValid(keypointsStream(side))) in[s].keypoints = &tf.keypoints[s];
    if (tf.isValid(controllerStream(side))) {
      controllers[s] = controllerPose(tf, s);
      in[s].X_HeadsetController = &controllers[s];
    }
  }
  return in;
}

// The robot starts where the operator starts: each arm at a cold solve of
// its first controller sample, held until that sample's frame.
void startArms(TeleopStep& step, const Timeline& timeline) {
  TimelineFrame tf;
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    for (std::size_t i = 0; i < timeline.frameCount(); ++i) {
      timeline.frame(i, tf);
      if (!tf.isValid(controllerStream(side))) continue;
      step.startArm(side, controllerPose(tf, TeleopLog::index(side)));
      break;
    }
  }
}

std::unique_ptr<twin::World> makeWorld(std::shared_ptr<const twin::RobotModel> model, const ReplayOptions& o,
                                       double control_hz) {
  twin::WorldOptions wo;
  wo.physics_hz = o.physics_hz;
  wo.control_hz = control_hz;
  wo.hand_self_contact = o.hand_self_contact;
  wo.bullet_hand_contact = o.bullet_hand_contact;
  wo.solver_iterations = o.solver_iterations;
  wo.solver_residual = o.solver_residual;
  wo.limit_rows = o.limit_rows;
  wo.motor_rows = o.motor_rows;
  return std::make_unique<twin::World>(std::move(model), wo);
}

// The wrists in the head frame: where the targets put them (for arms that
// held: the step reports targets only for tracked arms) and where the twin
// reached.
void wristPoses(const TeleopRig& rig, twin::KinematicsData& data, ReplayFrame& out) {
  const twin::RobotModel& m = *rig.model;
  const int head = m.frameIndex(twin::kHeadFrame);
  twin::forwardKinematics(m, out.q_target, data);
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    SideFrame& sf = out.side[TeleopLog::index(side)];
    const int tip = m.linkIndex(rig.arm(side).options().tip_link);
    if (!sf.arm_from_stream) sf.X_HeadWrist_target = data.X_WF[head].inverse() * data.X_WL[tip];
  }
  twin::forwardKinematics(m, out.q_achieved, data);
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    SideFrame& sf = out.side[TeleopLog::index(side)];
    const int tip = m.linkIndex(rig.arm(side).options().tip_link);
    sf.X_HeadWrist_achieved = data.X_WF[head].inverse() * data.X_WL[tip];
  }
}

}  // namespace

Replay::Replay(std::shared_ptr<const twin::RobotModel> model,
               std::array<std::shared_ptr<const retarget::HandMap>, 2> maps, retarget::WristCalibration calibration,
               ReplayOptions options)
    : rig_(makeTeleopRig(std::move(model), std::move(maps), std::move(calibration))), options_(options) {}

Replay::~Replay() = default;

void Replay::run(const Timeline& timeline, const std::function<void(const ReplayFrame&)>& on_frame) {
  std::unique_ptr<twin::World> world;
  if (options_.physics) {
    world = makeWorld(rig_->model, options_, timeline.rate());
    world->reset(rig_->posture);
  }
  TeleopStep step(rig_, options_.arm_velocity_scale);
  startArms(step, timeline);
  std::unique_ptr<twin::CollisionAudit> audit;
  std::unique_ptr<twin::PoseRepair> repair;
  if (options_.repair) {
    audit = std::make_unique<twin::CollisionAudit>(rig_->model);
    repair = std::make_unique<twin::PoseRepair>(*audit, *options_.repair);
  }
  Eigen::VectorXd repaired_last;
  twin::KinematicsData data(*rig_->model);
  TimelineFrame tf;
  ReplayFrame out;
  std::array<Eigen::Isometry3d, 2> controllers;
  for (std::size_t i = 0; i < timeline.frameCount(); ++i) {
    timeline.frame(i, tf);
    out.index = i;
    out.t = tf.t;
    out.subtask.assign(tf.subtask.begin(), tf.subtask.end());
    const std::array<SideStep, 2>& sides = step.step(teleopInput(tf, controllers), 1.0 / timeline.rate());
    for (int s = 0; s < 2; ++s) static_cast<SideStep&>(out.side[s]) = sides[s];
    out.q_target = step.q();
    if (repair) {
      out.repair = repair->repair(out.q_target, i > 0 ? &repaired_last : nullptr);
      repaired_last = out.q_target;
    }
    if (world) {
      if (i == 0) world->reset(out.q_target);
      world->control(out.q_target);
      out.q_achieved = world->state().q;
    } else {
      out.q_achieved = out.q_target;
    }
    wristPoses(*rig_, data, out);
    on_frame(out);
  }
}

std::string defaultHandMap(const twin::RobotModel& model, retarget::HandMapInput input, const std::string& maps_dir) {
  // Keypoints go to a keypoint map where the robot has one, else to its
  // glove map, fed through the human hand model.
  std::vector<const char*> order = {"manus_dg5f_egopi", "manus_inspire"};
  if (input == retarget::HandMapInput::kKeypointAngles) order.insert(order.begin(), "hamer_dg5f_egopi");
  const std::shared_ptr<const twin::RobotModel> borrowed(&model, [](const twin::RobotModel*) {});
  std::string tried;
  for (const char* name : order) {
    tried += (tried.empty() ? "" : ", ") + std::string(name);
    try {
      retarget::HandMap(retarget::loadHandMap(retarget::resolveHandMap(name, maps_dir)), borrowed, HandSide::kRight);
      return name;
    } catch (const twin::ModelError&) {
      // not this robot's hand
    }
  }
  throw std::runtime_error("no hand map preset fits robot '" + model.name + "' (tried " + tried + ")");
}

}  // namespace egotwin::replay
