#include "replay/replay_engine.h"

#include <stdexcept>

#include "retarget/dg5f_angles.h"
#include "retarget/keypoint_angles.h"
#include "twin/bullet_world.h"
#include "twin/errors.h"
#include "twin/kinematics.h"

namespace egotwin::replay {

using twin::HandSide;

struct Replay::Impl {
  std::unique_ptr<twin::World> world;
  std::array<std::unique_ptr<retarget::ArmTracker>, 2> trackers;
  std::array<retarget::HandTargets, 2> targets;
  twin::KinematicsData data;
  explicit Impl(const twin::RobotModel& m) : data(m) {}
};

Replay::Replay(std::shared_ptr<const twin::RobotModel> model,
               std::array<std::shared_ptr<const retarget::HandMap>, 2> maps, retarget::WristCalibration calibration,
               ReplayOptions options)
    : model_(std::move(model)), maps_(std::move(maps)), calibration_(std::move(calibration)), options_(options) {
  q_posture_ = model_->neutralConfiguration();
  retarget::applyPosture(*model_, calibration_, q_posture_);
  impl_ = std::make_unique<Impl>(*model_);
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    const int s = TeleopLog::index(side);
    retarget::ArmIkOptions o;
    o.tip_link = std::string(twin::toString(side)) + "_arm_link7";
    arms_[s] = std::make_unique<retarget::ArmIk>(model_, o);
    Eigen::VectorXd q(arms_[s]->dof());
    arms_[s]->extract(q_posture_, q);
    // The posture also anchors the IK's null-space term.
    o.posture = q;
    arms_[s] = std::make_unique<retarget::ArmIk>(model_, o);
    impl_->trackers[s] = std::make_unique<retarget::ArmTracker>(*arms_[s], q, options_.arm_velocity_scale, 1 + s);
    if (maps_[s]) {
      if (maps_[s]->side() != side) throw std::invalid_argument("replay: the " + std::string(twin::toString(side)) +
                                                                " hand's map is built for the other side");
      impl_->targets[s] = maps_[s]->initialTargets();
    }
  }
}

Replay::~Replay() = default;

// The robot starts where the operator starts: each arm at a cold solve
// (from the posture, with restarts, no step limit) of its first controller
// sample, held until that sample's frame.
void Replay::startArms(const Timeline& timeline) {
  const twin::RobotModel& m = *model_;
  Impl& im = *impl_;
  twin::forwardKinematics(m, q_posture_, im.data);
  std::mt19937 rng(1);
  TimelineFrame tf;
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    const int s = TeleopLog::index(side);
    const retarget::ArmIk& ik = *arms_[s];
    Eigen::VectorXd q0(ik.dof());
    ik.extract(q_posture_, q0);
    for (std::size_t i = 0; i < timeline.frameCount(); ++i) {
      timeline.frame(i, tf);
      if (!tf.isValid(controllerStream(side))) continue;
      Eigen::Isometry3d X_HC = Eigen::Isometry3d::Identity();
      X_HC.linear() = tf.controller_q[s].normalized().toRotationMatrix();
      X_HC.translation() = tf.controller_p[s];
      const Eigen::Isometry3d target = retarget::wristInLink(m, im.data, m.linkIndex(ik.options().base_link),
                                                             retarget::wristInHead(calibration_, side, X_HC));
      Eigen::VectorXd seed = q0, q(ik.dof());
      if (ik.solve(target, seed, q, &rng).success) q0 = q;
      break;
    }
    im.trackers[s]->reset(q0);
  }
}

void Replay::run(const Timeline& timeline, const std::function<void(const ReplayFrame&)>& on_frame) {
  const twin::RobotModel& m = *model_;
  Impl& im = *impl_;
  if (options_.physics) {
    twin::WorldOptions wo;
    wo.physics_hz = options_.physics_hz;
    wo.control_hz = timeline.rate();
    wo.hand_self_contact = options_.hand_self_contact;
    wo.solver_iterations = options_.solver_iterations;
    wo.solver_residual = options_.solver_residual;
    wo.limit_rows = options_.limit_rows;
    wo.motor_rows = options_.motor_rows;
    im.world = std::make_unique<twin::World>(model_, wo);
    im.world->reset(q_posture_);
  }
  TimelineFrame tf;
  ReplayFrame out;
  startArms(timeline);
  out.q_target = q_posture_;
  const int head = m.frameIndex(twin::kHeadFrame);
  retarget::GloveValues manus{};
  for (std::size_t i = 0; i < timeline.frameCount(); ++i) {
    timeline.frame(i, tf);
    out.index = i;
    out.t = tf.t;
    out.subtask.assign(tf.subtask.begin(), tf.subtask.end());
    twin::forwardKinematics(m, out.q_target, im.data);
    for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
      const int s = TeleopLog::index(side);
      SideFrame& sf = out.side[s];
      sf = SideFrame();
      // The hand: the stream the map reads, or one convertible to it.
      if (const retarget::HandMap* map = maps_[s].get()) {
        retarget::HandTargets& t = im.targets[s];
        const bool glove = tf.isValid(gloveStream(side));
        const bool keypoints = tf.isValid(keypointsStream(side));
        bool mapped = false;
        if (map->config().input == retarget::HandMapInput::kManus) {
          if (glove) {
            map->map(tf.glove[s].data(), retarget::kGloveValues, t);
            mapped = true;
          } else if (keypoints) {
            const retarget::KeypointAngles ka = retarget::keypointsToHandAngles(tf.keypoints[s], side);
            if (ka.ok) {
              manus = twin::anatomicalToManus(ka.angles, side);
              map->map(manus.data(), retarget::kGloveValues, t);
              mapped = true;
            } else {
              t.valid = false;
            }
          }
        } else {
          twin::HandAngles anatomical{};
          double fold = 0;
          bool ok = false;
          if (keypoints) {
            const retarget::KeypointAngles ka = retarget::keypointsToHandAngles(tf.keypoints[s], side);
            ok = ka.ok;
            anatomical = ka.angles;
            fold = retarget::littlePalmFold(tf.keypoints[s], side);
          } else if (glove) {
            anatomical = twin::manusToAnatomical(tf.glove[s], side);
            ok = true;
          }
          if (ok) {
            const retarget::Dg5fAngles a = retarget::dg5fJointOrderAngles(anatomical, fold);
            map->map(a.data(), 20, t);
            mapped = true;
          } else if (glove || keypoints) {
            t.valid = false;
          }
        }
        sf.hand_from_stream = mapped && t.valid;
        sf.hand_refused = (glove || keypoints) && !(mapped && t.valid);
        sf.clamped = sf.hand_from_stream ? t.clamped_count : 0;
        sf.hand = &t;
        map->apply(t, out.q_target);
      }
      // The arm: the controller's wrist, through the calibration and the head.
      retarget::ArmTracker& tracker = *im.trackers[s];
      const retarget::ArmIk& ik = *arms_[s];
      if (tf.isValid(controllerStream(side))) {
        Eigen::Isometry3d X_HC = Eigen::Isometry3d::Identity();
        X_HC.linear() = tf.controller_q[s].normalized().toRotationMatrix();
        X_HC.translation() = tf.controller_p[s];
        sf.X_HeadWrist_target = retarget::wristInHead(calibration_, side, X_HC);
        const Eigen::Isometry3d target =
            retarget::wristInLink(m, im.data, m.linkIndex(ik.options().base_link), sf.X_HeadWrist_target);
        sf.ik = tracker.track(target, 1.0 / timeline.rate());
        sf.arm_from_stream = true;
      }
      ik.insert(tracker.q(), out.q_target);
    }
    if (options_.physics) {
      if (i == 0) im.world->reset(out.q_target);
      im.world->control(out.q_target);
      out.q_achieved = im.world->state().q;
    } else {
      out.q_achieved = out.q_target;
    }
    // Wrist poses in the head frame, targeted (after IK) and achieved.
    twin::forwardKinematics(m, out.q_target, im.data);
    for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
      const int s = TeleopLog::index(side);
      const int tip = m.linkIndex(arms_[s]->options().tip_link);
      if (!out.side[s].arm_from_stream)
        out.side[s].X_HeadWrist_target = im.data.X_WF[head].inverse() * im.data.X_WL[tip];
    }
    twin::forwardKinematics(m, out.q_achieved, im.data);
    for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
      const int s = TeleopLog::index(side);
      const int tip = m.linkIndex(arms_[s]->options().tip_link);
      out.side[s].X_HeadWrist_achieved = im.data.X_WF[head].inverse() * im.data.X_WL[tip];
    }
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
