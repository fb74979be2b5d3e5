#include "twin/pose_repair.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace egotwin::twin {

PoseRepair::PoseRepair(const CollisionAudit& audit, PoseRepairOptions options)
    : audit_(audit), options_(options), variables_(audit.model()), data_(audit.model()) {
  if (!(options_.margin >= 0) || !(options_.allowed_depth >= 0) || !(options_.tolerance > 0) ||
      !(options_.smoothness >= 0) || !(options_.activation >= 0) || options_.max_iterations < 1 ||
      options_.max_sweeps < 1 || !(options_.step > 0))
    throw std::invalid_argument(
        "repair: margin, allowed_depth, smoothness and activation >= 0, tolerance and step > 0, iterations and "
        "sweeps >= 1");
  const RobotModel& m = audit.model();
  const std::vector<int>& coordinates = variables_.coordinates;
  const int n = variables_.size();
  lower_.resize(n);
  upper_.resize(n);
  for (int j = 0; j < n; ++j) {
    lower_[j] = m.q_lower[coordinates[j]];
    upper_[j] = m.q_upper[coordinates[j]];
  }
}

// The deepest overlap of any audited pair at q (m, >= 0).
double PoseRepair::deepest(const Eigen::VectorXd& q) {
  forwardKinematics(audit_.model(), q, data_);
  audit_.check(data_, 0.0, close_, &cache_);
  double depth = 0;
  for (const auto& d : close_) depth = std::max(depth, -d.distance);
  return depth;
}

// The rows of the pairs near the margin at q: A dx >= margin - d.
void PoseRepair::linearise(const Eigen::VectorXd& q) {
  const RobotModel& m = audit_.model();
  forwardKinematics(m, q, data_);
  audit_.check(data_, options_.margin + options_.activation, close_, &cache_);
  // Pairs met earlier in this repair stay in, measured where they are now.
  for (const auto& d : close_) {
    const std::pair<int, int> key{d.link_a, d.link_b};
    if (std::find(remembered_.begin(), remembered_.end(), key) == remembered_.end()) remembered_.push_back(key);
  }
  for (const std::pair<int, int>& key : remembered_) {
    const bool present = std::any_of(close_.begin(), close_.end(), [&](const LinkPairDistance& d) {
      return d.link_a == key.first && d.link_b == key.second;
    });
    if (!present) close_.push_back(audit_.geometry().distance(data_, key.first, key.second));
  }
  const int n = variables_.size();
  A_.setZero(static_cast<int>(close_.size()), n);
  b_.setZero(static_cast<int>(close_.size()));
  int k = 0;
  for (const LinkPairDistance& d : close_) {
    if (!addDistanceRow(m, data_, d, variables_, scratch_, A_.row(k))) continue;
    if (A_.row(k).squaredNorm() < 1e-18) {  // no hand joint moves the pair: the row is reused
      A_.row(k).setZero();
      continue;
    }
    b_[k] = options_.margin - d.distance;
    ++k;
  }
  A_.conservativeResize(k, n);
  b_.conservativeResize(k);
}

// min 1/2 sum h_j (x_j - x0_j)^2  s.t.  A (x - x_lin) >= b, lower <= x <= upper,
// with x_lin the linearisation point, given in x (and overwritten with the
// solution). Hildreth: coordinate ascent on the multipliers, x = x0 + H^-1 C^T mu.
void PoseRepair::solve(const Eigen::VectorXd& x0, const Eigen::VectorXd& h, Eigen::VectorXd& x) {
  const int k = static_cast<int>(A_.rows()), n = static_cast<int>(x0.size());
  Eigen::VectorXd rhs = b_ + A_ * x;  // A x >= rhs
  // The limits, and no further than `step` from the linearisation point.
  low_ = lower_.cwiseMax((x.array() - options_.step).matrix());
  up_ = upper_.cwiseMin((x.array() + options_.step).matrix());
  const Eigen::VectorXd hinv = h.cwiseInverse();
  Eigen::VectorXd row_weight(k);
  for (int i = 0; i < k; ++i) row_weight[i] = A_.row(i).cwiseAbs2().dot(hinv.transpose());
  x = x0;
  mu_.setZero(k);
  mu_low_.setZero(n);
  mu_up_.setZero(n);
  for (int sweep = 0; sweep < options_.max_sweeps; ++sweep) {
    double change = 0;
    for (int i = 0; i < k; ++i) {
      const double next = std::max(0.0, mu_[i] + (rhs[i] - A_.row(i).dot(x)) / row_weight[i]);
      const double step = next - mu_[i];
      if (step == 0) continue;
      mu_[i] = next;
      x += step * A_.row(i).transpose().cwiseProduct(hinv);
      change = std::max(change, std::abs(step) * std::sqrt(row_weight[i]));
    }
    for (int j = 0; j < n; ++j) {  // x_j >= lower_j and -x_j >= -upper_j
      if (std::isfinite(low_[j])) {
        const double next = std::max(0.0, mu_low_[j] + (low_[j] - x[j]) * h[j]);
        x[j] += (next - mu_low_[j]) * hinv[j];
        change = std::max(change, std::abs(next - mu_low_[j]) * std::sqrt(hinv[j]));
        mu_low_[j] = next;
      }
      if (std::isfinite(up_[j])) {
        const double next = std::max(0.0, mu_up_[j] + (x[j] - up_[j]) * h[j]);
        x[j] -= (next - mu_up_[j]) * hinv[j];
        change = std::max(change, std::abs(next - mu_up_[j]) * std::sqrt(hinv[j]));
        mu_up_[j] = next;
      }
    }
    if (change < 1e-10) break;
  }
  x = x.cwiseMax(low_).cwiseMin(up_);  // the last sweep's rounding, within the bounds
}

void PoseRepair::place(const Eigen::VectorXd& x, Eigen::VectorXd& q) const {
  for (int j = 0; j < variables_.size(); ++j) q[variables_.coordinates[j]] = x[j];
  audit_.model().applyMimic(q);
}

PoseRepairResult PoseRepair::repair(Eigen::VectorXd& q, const Eigen::VectorXd* previous) {
  PoseRepairResult r;
  const std::vector<int>& coordinates = variables_.coordinates;
  const int n = variables_.size();
  Eigen::VectorXd x_map(n);
  bool within = true;
  for (int j = 0; j < n; ++j) {
    x_map[j] = q[coordinates[j]];
    within = within && x_map[j] >= lower_[j] && x_map[j] <= upper_[j];
  }
  r.deepest_after = deepest(q);
  if (within && r.deepest_after <= options_.allowed_depth) return r;  // valid: unchanged
  r.changed = true;
  // The cost: unit joint weights and the pull toward the previous pose.
  Eigen::VectorXd h = Eigen::VectorXd::Ones(n), x0 = x_map;
  if (previous && options_.smoothness > 0) {
    const double s = options_.smoothness;
    for (int j = 0; j < n; ++j) x0[j] = (x_map[j] + s * (*previous)[coordinates[j]]) / (1 + s);
    h.array() += s;
  }
  Eigen::VectorXd x = x_map.cwiseMax(lower_).cwiseMin(upper_);
  Eigen::VectorXd trial = q, best = q;
  double best_depth = r.deepest_after;
  remembered_.clear();
  for (r.iterations = 0; r.iterations < options_.max_iterations;) {
    place(x, trial);
    linearise(trial);
    ++r.iterations;
    solve(x0, h, x);
    place(x, trial);
    const double depth = deepest(trial);
    if (depth < best_depth) best_depth = depth, best = trial;
    if (depth <= options_.tolerance) break;
  }
  // The last step that met the tolerance, else the shallowest seen.
  q = best;
  r.deepest_after = best_depth;
  r.failed = r.deepest_after > options_.allowed_depth;
  for (int j = 0; j < n; ++j)
    r.max_joint_change = std::max(r.max_joint_change, std::abs(q[coordinates[j]] - x_map[j]));
  return r;
}

}  // namespace egotwin::twin
