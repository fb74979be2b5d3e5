// Hand self-contact as constraints on the velocities the drive commands:
// the links of one hand do not pass into each other.
//
// Ports: in  RobotModel, the link poses at the step's start, the drive's
//            commanded velocities v (nq) and the step h (s);
//        out v projected so that every hand pair within the margin closes
//            at most its gap in the step and an overlapping pair opens by
//            a share of its depth per step; the contacts that acted.
// Called by the Bullet world's computed-torque drive (twin/bullet_world.cc)
// instead of Bullet's contact rows.
//
// The drive reaches its commanded joint velocities within the step (within
// each actuator's effort), so rigid, frictionless contact between two of a
// hand's links is a condition on those velocities: for each pair closer than
// the margin, with gap d (m, < 0 inside), witness points p_a, p_b and
// normal n from a to b, n . (v_b(p_b) - v_a(p_a)) = A v >= -d / h (d >= 0) or
// >= -erp d / h (d < 0). The nearest v to the commanded one (Euclidean, in
// the hand's independent coordinates, mimic followers folded into their
// leaders) that meets all of them comes from projected Gauss-Seidel on the
// contacts' multipliers. Distances come from the audit's geometry
// (twin/self_collision.h) over the pairs of handSelfContactPairs, with a
// cache across steps.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <utility>
#include <vector>

#include "twin/kinematics.h"
#include "twin/robot_model.h"
#include "twin/self_collision.h"

namespace egotwin::twin {

// The hands' independent coordinates (the variables of a projection over
// hand poses or velocities) and, per coordinate of the model, its variable:
// its own, its mimic leader's, or -1 outside the hands.
struct HandVariables {
  explicit HandVariables(const RobotModel& model);
  std::vector<int> coordinates;
  std::vector<int> variable_of;
  int size() const { return static_cast<int>(coordinates.size()); }
};

// Scratch for distanceRow: the two links' Jacobians and a row over every coordinate.
struct DistanceRowScratch {
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_a, J_b;
  Eigen::RowVectorXd full;
};

// How a pair's signed distance changes with the variables:
// n . (J_b(p_b) - J_a(p_a)), n from a to b, mimic followers folded into
// their leaders; added into `row` (zeroed by the caller, one entry per
// variable). False, leaving the row alone, where the witness points give no
// direction (touching). `data` at the pair's configuration.
bool addDistanceRow(const RobotModel& model, const KinematicsData& data, const LinkPairDistance& d,
                    const HandVariables& variables, DistanceRowScratch& scratch,
                    Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row);

struct HandContactOptions {
  double margin = 0.002;    // m: pairs closer than this take part
  double erp = 0.2;         // share of an overlap removed per step
  int iterations = 30;      // Gauss-Seidel sweeps over the contacts, at most
  double tolerance = 1e-7;  // m/s: a sweep that changes no contact's velocity by more stops early
};

class HandContact {
 public:
  // Throws std::invalid_argument for options out of range.
  HandContact(std::shared_ptr<const RobotModel> model, HandContactOptions options = {});
  ~HandContact();

  // data: the link poses at the step's start. v: the commanded velocities
  // (rad/s or m/s, nq) of the independent coordinates; followers' entries
  // are left as they are. Returns the number of contacts that pushed back.
  int project(const KinematicsData& data, double h, Eigen::VectorXd& v);

  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }

 private:
  std::shared_ptr<const RobotModel> model_;
  HandContactOptions options_;
  SelfCollision geometry_;
  std::vector<std::pair<int, int>> pairs_;
  CollisionCache cache_;
  HandVariables variables_;
  std::vector<LinkPairDistance> close_;
  Eigen::MatrixXd A_;          // contacts x variables
  std::vector<std::vector<int>> nonzero_;  // per contact row, its nonzero variables
  Eigen::VectorXd b_, lambda_, x_, row_norm_;
  DistanceRowScratch scratch_;
};

}  // namespace egotwin::twin
