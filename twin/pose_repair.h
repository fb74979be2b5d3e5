// Collision-free repair of mapped hand poses: each frame's targets q_map
// replaced by the nearest pose of the hands' joints (a weighted joint-space
// norm, plus a pull toward the previous repaired frame) that is within the
// joint limits and has no audited pair overlapping. Touching stays allowed
// (a pinch's pads meet), passing into each other does not.
//
// A pose with no pair deeper than `allowed_depth` (1 mm: what the audit
// counts as a collision) comes back unchanged, so repair is a projection: a
// repaired pose repaired again is unchanged. Otherwise a sequential QP: at
// each step the signed distances of the pairs within `activation` of the
// margin (and of every pair met in earlier steps of the same repair, so that
// a finger freed from one contact does not swing through another) are
// linearised from their witness points and the link Jacobians
// (d + n . (J_b(p_b) - J_a(p_a)) dq >= margin, n from a to b, mimic
// followers folded into their leaders); the QP (diagonal cost, those rows
// and the limits) is solved on its dual by Hildreth's coordinate ascent,
// which is exact for it and needs no factorisation: a hand has at most 20
// variables and a few dozen rows.
//
// Ports: in  a CollisionAudit (its pairs and geometry), a configuration q
//            (the hands' targets in it), the previous repaired q or none;
//        out q with the hands' coordinates repaired; what it took
//            (PoseRepairResult).
// Called by the audit (replay/report/audit_report.cc) and its benchmark.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "twin/collision_audit.h"
#include "twin/hand_contact.h"
#include "twin/kinematics.h"
#include "twin/pose_repair_options.h"

namespace egotwin::twin {


struct PoseRepairResult {
  bool changed = false;       // the pose needed repair
  bool failed = false;        // repaired, but a pair is still deeper than allowed_depth
  int iterations = 0;         // linearisations taken
  double max_joint_change = 0;  // rad (m for prismatic joints), over the hands' coordinates
  double deepest_after = 0;     // m, >= 0: the deepest overlap left
};

class PoseRepair {
 public:
  // Throws std::invalid_argument for options out of range.
  explicit PoseRepair(const CollisionAudit& audit, PoseRepairOptions options = {});

  // Repairs the hands' coordinates of q in place (the rest is left as it
  // is; mimic followers follow their leaders). `previous`: the last repaired
  // configuration of the same stream, or null.
  PoseRepairResult repair(Eigen::VectorXd& q, const Eigen::VectorXd* previous = nullptr);

  const std::vector<int>& coordinates() const { return variables_.coordinates; }
  const PoseRepairOptions& options() const { return options_; }

 private:
  double deepest(const Eigen::VectorXd& q);
  void linearise(const Eigen::VectorXd& q);
  void solve(const Eigen::VectorXd& x0, const Eigen::VectorXd& h, Eigen::VectorXd& x);
  void place(const Eigen::VectorXd& x, Eigen::VectorXd& q) const;

  const CollisionAudit& audit_;
  PoseRepairOptions options_;
  HandVariables variables_;  // the hands' independent coordinates: the QP's variables
  KinematicsData data_;
  CollisionCache cache_;
  std::vector<LinkPairDistance> close_;
  std::vector<std::pair<int, int>> remembered_;  // this repair's pairs so far: kept in the QP once met
  Eigen::MatrixXd A_;      // rows x variables: the linearised distances
  Eigen::VectorXd b_;      // rows: A x >= b
  Eigen::VectorXd lower_, upper_;  // per variable: the limits
  Eigen::VectorXd low_, up_;       // per variable: this step's bounds (limits and trust region)
  Eigen::VectorXd mu_, mu_low_, mu_up_;
  DistanceRowScratch scratch_;
};

}  // namespace egotwin::twin
