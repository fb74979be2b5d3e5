#include "twin/hand_contact.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "twin/bullet_world.h"

namespace egotwin::twin {

HandVariables::HandVariables(const RobotModel& m) {
  variable_of.assign(m.nq, -1);
  for (int c = 0; c < m.nq; ++c) {
    if (m.isMimic(c) || m.link_mount[m.joint_child[m.q_joint[c]]].empty()) continue;
    variable_of[c] = static_cast<int>(coordinates.size());
    coordinates.push_back(c);
  }
  for (int c = 0; c < m.nq; ++c)
    if (m.isMimic(c) && variable_of[m.q_mimic_leader[c]] >= 0) variable_of[c] = variable_of[m.q_mimic_leader[c]];
}

bool addDistanceRow(const RobotModel& m, const KinematicsData& data, const LinkPairDistance& d,
                    const HandVariables& variables, DistanceRowScratch& scratch,
                    Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row) {
  Eigen::Vector3d normal = d.p_b - d.p_a;
  const double length = normal.norm();
  // p_b - p_a = d n whether apart or inside; touching points give no direction.
  if (length < 1e-12 || std::abs(d.distance) < 1e-12) return false;
  normal *= (d.distance > 0 ? 1.0 : -1.0) / length;
  linkJacobian(m, data, d.link_a, data.X_WL[d.link_a].inverse() * d.p_a, scratch.J_a);
  linkJacobian(m, data, d.link_b, data.X_WL[d.link_b].inverse() * d.p_b, scratch.J_b);
  scratch.full.noalias() = normal.transpose() * (scratch.J_b.topRows<3>() - scratch.J_a.topRows<3>());
  for (int c = 0; c < m.nq; ++c) {
    const int var = variables.variable_of[c];
    if (var < 0 || scratch.full[c] == 0) continue;
    // A follower moves multiplier times its leader: its column folds in.
    row[var] += m.isMimic(c) ? m.q_mimic_multiplier[c] * scratch.full[c] : scratch.full[c];
  }
  return true;
}

HandContact::HandContact(std::shared_ptr<const RobotModel> model, HandContactOptions options)
    : model_(model), options_(options), geometry_(model), pairs_(handSelfContactPairs(*model)), variables_(*model) {
  if (!(options_.margin >= 0) || !(options_.erp >= 0 && options_.erp <= 1) || options_.iterations < 1)
    throw std::invalid_argument("HandContactOptions: margin >= 0, erp in [0, 1] and iterations >= 1");
  const RobotModel& m = *model_;
  // Pairs without geometry on both links never touch.
  pairs_.erase(std::remove_if(pairs_.begin(), pairs_.end(),
                              [&](const std::pair<int, int>& p) {
                                return m.link_collisions[p.first].empty() || m.link_collisions[p.second].empty();
                              }),
               pairs_.end());
  x_.resize(variables_.size());
}

HandContact::~HandContact() = default;

int HandContact::project(const KinematicsData& data, double h, Eigen::VectorXd& v) {
  const RobotModel& m = *model_;
  geometry_.closePairs(data, pairs_, options_.margin, close_, &cache_);
  const int k = static_cast<int>(close_.size()), n = variables_.size();
  if (k == 0 || n == 0) return 0;
  A_.setZero(k, n);
  if (static_cast<int>(nonzero_.size()) < k) nonzero_.resize(k);
  b_.resize(k);
  row_norm_.resize(k);
  for (int i = 0; i < k; ++i) {
    const LinkPairDistance& d = close_[i];
    if (!addDistanceRow(m, data, d, variables_, scratch_, A_.row(i))) {
      row_norm_[i] = 0;
      b_[i] = 0;
      nonzero_[i].clear();
      continue;
    }
    // A row touches the two links' fingers only: its nonzeros, for the sweeps.
    nonzero_[i].clear();
    for (int j = 0; j < n; ++j)
      if (A_(i, j) != 0) nonzero_[i].push_back(j);
    row_norm_[i] = A_.row(i).squaredNorm();
    b_[i] = d.distance >= 0 ? -d.distance / h : -options_.erp * d.distance / h;
  }
  for (int j = 0; j < n; ++j) x_[j] = v[variables_.coordinates[j]];
  lambda_.setZero(k);
  for (int sweep = 0; sweep < options_.iterations; ++sweep) {
    double change = 0;
    for (int i = 0; i < k; ++i) {
      if (row_norm_[i] < 1e-18) continue;
      double r = -b_[i];
      for (int j : nonzero_[i]) r += A_(i, j) * x_[j];
      const double next = std::max(0.0, lambda_[i] - r / row_norm_[i]);
      const double step = next - lambda_[i];
      if (step == 0) continue;
      lambda_[i] = next;
      for (int j : nonzero_[i]) x_[j] += step * A_(i, j);
      change = std::max(change, std::abs(step) * std::sqrt(row_norm_[i]));
    }
    if (change < options_.tolerance) break;
  }
  for (int j = 0; j < n; ++j) v[variables_.coordinates[j]] = x_[j];
  return static_cast<int>((lambda_.array() > 0).count());
}

}  // namespace egotwin::twin
