#include <gtest/gtest.h>

#include <random>

#include "predictor/unicycle_model.hpp"

namespace trajfuse {
namespace {

using State = UnicycleModel::State;
using Control = UnicycleModel::Control;

TEST(UnicycleModel, StraightAccelerationMatchesMidpointKinematics) {
  const UnicycleModel m(0.5, 40.0);
  const State x(1.0, 2.0, 0.0, 10.0);
  const State n = m.f(x, Control(2.0, 0.0));
  // v_mid = 10 + 2 * 0.25 = 10.5, so px advances 10.5 * 0.5 = 5.25 m.
  EXPECT_DOUBLE_EQ(n[0], 6.25);
  EXPECT_DOUBLE_EQ(n[1], 2.0);
  EXPECT_DOUBLE_EQ(n[2], 0.0);
  EXPECT_DOUBLE_EQ(n[3], 11.0);
}

TEST(UnicycleModel, TurnUsesMidpointHeading) {
  const UnicycleModel m(0.5, 40.0);
  const State x(0.0, 0.0, 0.3, 8.0);
  const State n = m.f(x, Control(0.0, 0.4));
  // theta_mid = 0.3 + 0.4 * 0.25 = 0.4; step length 8 * 0.5 = 4.
  EXPECT_DOUBLE_EQ(n[0], 4.0 * std::cos(0.4));
  EXPECT_DOUBLE_EQ(n[1], 4.0 * std::sin(0.4));
  EXPECT_DOUBLE_EQ(n[2], 0.5);
  EXPECT_DOUBLE_EQ(n[3], 8.0);
}

TEST(UnicycleModel, SpeedIsClippedToZeroAndNeverReverses) {
  const UnicycleModel m(0.5, 40.0);
  const State x(0.0, 0.0, 0.0, 1.0);
  const State n = m.f(x, Control(-8.0, 0.0));
  // v_mid = clip(1 - 2, 0, 40) = 0: no motion; v' = clip(1 - 4) = 0.
  EXPECT_DOUBLE_EQ(n[0], 0.0);
  EXPECT_DOUBLE_EQ(n[3], 0.0);
}

TEST(UnicycleModel, HeadingIsWrapped) {
  const UnicycleModel m(0.5, 40.0);
  const State n = m.f(State(0, 0, 3.1, 1.0), Control(0.0, 1.0));
  EXPECT_NEAR(n[2], 3.6 - 2.0 * kPi, 1e-12);
}

// Central finite differences of f against the analytic Jacobian, at random
// states away from the clip boundaries (where f is smooth).
TEST(UnicycleModel, JacobianMatchesCentralFiniteDifferences) {
  const UnicycleModel m(0.5, 40.0);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> pos(-100, 100), th(-3.0, 3.0), vel(1.0, 35.0),
      acc(-1.5, 1.5), om(-1.0, 1.0);
  const double h = 1e-6;
  for (int trial = 0; trial < 500; ++trial) {
    const State x(pos(rng), pos(rng), th(rng), vel(rng));
    const Control u(acc(rng), om(rng));
    const auto J = m.jacobian(x, u);
    for (int j = 0; j < 4; ++j) {
      State xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      State d = (m.f(xp, u) - m.f(xm, u));
      d[2] = wrap_angle(d[2]);
      d /= 2.0 * h;
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(J(i, j), d[i], 1e-6 * (1.0 + std::abs(d[i])))
            << "entry (" << i << ", " << j << ") trial " << trial;
      }
    }
  }
}

TEST(UnicycleModel, JacobianKeepsItsFormWhenTheSpeedClipIsActive) {
  const UnicycleModel m(0.5, 40.0);
  const State x(0.0, 0.0, 0.7, 0.5);
  const auto J = m.jacobian(x, Control(-4.0, 0.2));  // v_mid clipped to 0
  const double theta_mid = 0.7 + 0.05;
  EXPECT_DOUBLE_EQ(J(0, 2), 0.0);  // -v_mid sin(theta_mid) dt with v_mid = 0
  EXPECT_DOUBLE_EQ(J(0, 3), std::cos(theta_mid) * 0.5);
  EXPECT_DOUBLE_EQ(J(1, 3), std::sin(theta_mid) * 0.5);
  EXPECT_DOUBLE_EQ(J(3, 3), 1.0);
}

TEST(UnicycleModel, CombinedTransitionEqualsFAndJacobianExactly) {
  const UnicycleModel m(0.5, 40.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u01(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const State x(50 * u01(rng), 50 * u01(rng), 3.1 * u01(rng), 20 + 20 * u01(rng));
    const Control u(6 * u01(rng), u01(rng));
    UnicycleModel::Jacobian F;
    const State n = m.f_with_jacobian(x, u, F);
    EXPECT_EQ(n, m.f(x, u));
    EXPECT_EQ(F, m.jacobian(x, u));
  }
}

}  // namespace
}  // namespace trajfuse
