// The robot as a Bullet btMultiBody (Featherstone, fixed base, double
// precision), under PD position control: a backend mirror of RobotState.
//
// Ports: in  RobotModel, joint targets (nq) at the control rate;
//        out RobotState (q, qd) and link poses after each physics step.
// Called by replay (and, later, the server's live stream). Bullet headers
// stay in the .cc: no caller needs BT_USE_DOUBLE_PRECISION.
#pragma once

#include <Eigen/Geometry>

#include <memory>
#include <utility>
#include <vector>

#include "twin/kinematics.h"
#include "twin/robot_model.h"

namespace egotwin::twin {

struct WorldOptions {
  double physics_hz = 1000;  // Bullet step rate
  double control_hz = 100;   // target update rate of control()
  bool gravity = true;       // -9.81 m/s^2 along the root link's z
  // Joint torques that cancel gravity at the current q, as the robot's own
  // controllers do, outside the effort cap; the PD then only answers for
  // motion. (With motor rows, added each step; with the computed-torque
  // drive, gravity's share of its torques is left out of the cap.)
  bool gravity_compensation = true;
  // PD at velocity level (as pybullet's POSITION_CONTROL): each step a
  // joint is driven toward velocity
  //   position_gain * (q* - q) / h + velocity_gain * (qd* - qd) + qd,
  // h = 1/physics_hz, bounded by the joint's velocity limit, with at most
  // effort (N m or N) of torque. Dimensionless gains.
  double position_gain = 0.05;
  double velocity_gain = 1.0;
  // How that PD acts. false (default): joint torques from the model's
  // inverse dynamics that reach the target velocity in one step (a
  // computed-torque servo, no solver rows). true: a Bullet motor row per
  // joint, solved with the contacts and limits (docs/physics.md compares them).
  bool motor_rows = false;
  double default_effort = 20;    // N m or N, where the URDF gives none
  double default_velocity = 5;   // rad/s or m/s, where the URDF gives none
  // The constraint solver's sweeps per step: at most solver_iterations,
  // fewer once the squared residual falls below solver_residual. Mimic
  // gears need the iterations while an arm swings (docs/physics.md).
  int solver_iterations = 100;
  double solver_residual = 1e-8;
  // Links of one hand collide with each other (not links of one rigid
  // body or of two bodies joined by a joint); hands never collide with the
  // arms or each other here. Needs geometry that is clear of itself in the
  // open hand: the embedded models' (docs/models.md), not the vendor hulls.
  bool hand_self_contact = false;
  // How: false (default), as constraints on the computed-torque drive's
  // commanded velocities (twin/hand_contact.h, frictionless); true, or with
  // motor rows, as Bullet's contact rows (normal and friction rows per
  // contact point, each a pass over the tree: several times slower).
  bool bullet_hand_contact = false;
  // Bullet limit rows on every revolute and prismatic joint. The hard stop
  // after each step keeps every coordinate inside its limits either way;
  // the rows add the limit's reaction inside the step. Bullet makes a
  // joint's rows only while it is on or past a stop (where the hard stop
  // puts it), two rows each, each O(links) on one multibody.
  bool limit_rows = true;
};

// The link pairs that collide under hand_self_contact: two links of one
// hand, not of one rigid body nor of two bodies joined by a movable joint.
// Each pair once, link_a < link_b, in link order.
std::vector<std::pair<int, int>> handSelfContactPairs(const RobotModel& model);

class World {
 public:
  explicit World(std::shared_ptr<const RobotModel> model, WorldOptions options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const RobotModel& model() const { return *model_; }
  const WorldOptions& options() const { return options_; }

  // Places the robot at q (mimic followers taken as given), at rest, with the
  // PD targets set to q.
  void reset(const Eigen::VectorXd& q);
  // PD targets for every coordinate (rad or m); mimic followers' entries are
  // ignored: gear constraints tie them to their leaders. qd_target defaults to 0.
  void setTargets(const Eigen::VectorXd& q_target);
  void setTargets(const Eigen::VectorXd& q_target, const Eigen::VectorXd& qd_target);
  // One physics step of 1/physics_hz.
  void step();
  // Sets the targets and runs one control period (physics_hz / control_hz steps).
  void control(const Eigen::VectorXd& q_target);

  RobotState state() const;
  // Every link's URDF frame in the root link frame.
  std::vector<Eigen::Isometry3d> linkPoses() const;
  double time() const { return time_; }  // s since reset

 private:
  struct Impl;
  bool bulletHandContact() const;
  void compensateGravity();
  void driveJoints();
  std::shared_ptr<const RobotModel> model_;
  WorldOptions options_;
  std::unique_ptr<Impl> impl_;
  double time_ = 0;
};

}  // namespace egotwin::twin
