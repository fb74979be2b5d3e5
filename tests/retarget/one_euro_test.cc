#include "retarget/one_euro.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace egotwin::retarget {
namespace {

Eigen::VectorXd scalar(double v) { return Eigen::VectorXd::Constant(1, v); }

TEST(OneEuroFilter, BetaZeroIsTheFirstOrderLowPassOfThePaper) {
  // 0 then 1 at 100 Hz with a 1 Hz cutoff: tau = 1 / (2 pi), alpha = 1 / (1 + 100 tau).
  OneEuroFilter f({1.0, 0.0, 1.0});
  EXPECT_EQ(f.filter(scalar(0), 0.0)[0], 0.0);  // the first sample passes through
  const double a = 1.0 / (1.0 + 100.0 / (2 * M_PI));
  double expected = 0;
  for (int k = 1; k <= 50; ++k) {
    expected += a * (1 - expected);
    EXPECT_NEAR(f.filter(scalar(1), 0.01 * k)[0], expected, 1e-12) << k;
  }
}

TEST(OneEuroFilter, SteadiesAStillHandAndFollowsAMovingOne) {
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0, 0.01);
  // A still joint with 10 mrad of noise: the filtered spread is far smaller.
  OneEuroFilter still({1.0, 0.5, 1.0});
  double raw = 0, filtered = 0;
  for (int k = 0; k < 2000; ++k) {
    const double n = noise(rng), y = still.filter(scalar(n), 0.01 * k)[0];
    if (k >= 200) {
      raw += n * n;
      filtered += y * y;
    }
  }
  EXPECT_LT(std::sqrt(filtered / raw), 0.3);
  // A ramp of 2 rad/s: beta > 0 lags less than the plain low-pass (beta 0).
  OneEuroFilter plain({1.0, 0.0, 1.0}), adaptive({1.0, 0.5, 1.0});
  double lag_plain = 0, lag_adaptive = 0;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k, x = 2 * t;
    lag_plain = x - plain.filter(scalar(x), t)[0];
    lag_adaptive = x - adaptive.filter(scalar(x), t)[0];
  }
  EXPECT_GT(lag_plain, 0.2);
  EXPECT_LT(lag_adaptive, 0.5 * lag_plain);
}

TEST(OneEuroFilter, RestartsOnTimeGoingBackOrANewSize) {
  OneEuroFilter f;
  f.filter(scalar(0), 1.0);
  f.filter(scalar(1), 1.01);
  EXPECT_EQ(f.filter(scalar(5), 0.5)[0], 5.0);  // back in time: passes through
  EXPECT_EQ(f.filter(Eigen::VectorXd::Constant(3, 2.0), 0.6), Eigen::VectorXd::Constant(3, 2.0));
  EXPECT_THROW(OneEuroFilter({0.0, 0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(OneEuroFilter({1.0, -1.0, 1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace egotwin::retarget
