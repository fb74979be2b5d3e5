#include "retarget/one_euro.h"

#include <cmath>
#include <stdexcept>

namespace egotwin::retarget {

namespace {

double alpha(double cutoff_hz, double dt) {
  const double tau = 1.0 / (2.0 * M_PI * cutoff_hz);
  return 1.0 / (1.0 + tau / dt);
}

}  // namespace

OneEuroFilter::OneEuroFilter(const OneEuroOptions& options) : options_(options) {
  if (!(options.min_cutoff > 0) || !(options.d_cutoff > 0) || !(options.beta >= 0) ||
      !std::isfinite(options.min_cutoff + options.d_cutoff + options.beta))
    throw std::invalid_argument("One-Euro filter: min_cutoff and d_cutoff must be positive and beta at least 0");
}

const Eigen::VectorXd& OneEuroFilter::filter(const Eigen::VectorXd& x, double t) {
  if (!started_ || x.size() != x_hat_.size() || !(t > t_)) {
    x_hat_ = x;
    dx_hat_ = Eigen::VectorXd::Zero(x.size());
    t_ = t;
    started_ = true;
    return x_hat_;
  }
  const double dt = t - t_;
  t_ = t;
  const double a_d = alpha(options_.d_cutoff, dt);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double dx = (x[i] - x_hat_[i]) / dt;
    dx_hat_[i] += a_d * (dx - dx_hat_[i]);
    const double cutoff = options_.min_cutoff + options_.beta * std::abs(dx_hat_[i]);
    x_hat_[i] += alpha(cutoff, dt) * (x[i] - x_hat_[i]);
  }
  return x_hat_;
}

}  // namespace egotwin::retarget
