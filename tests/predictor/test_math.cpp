#include <gtest/gtest.h>

#include <cmath>

#include "predictor/math.hpp"

namespace trajfuse {
namespace {

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), -kPi);   // +pi is outside [-pi, pi)
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), -kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(3.0 * kPi), -kPi);
  EXPECT_NEAR(wrap_angle(2.0 * kPi), 0.0, 1e-15);
  EXPECT_NEAR(wrap_angle(-1.5 * kPi), 0.5 * kPi, 1e-15);
  EXPECT_NEAR(wrap_angle(1.5 * kPi), -0.5 * kPi, 1e-15);
  EXPECT_NEAR(wrap_angle(100.0), 100.0 - 32.0 * kPi, 1e-12);
}

TEST(WrapAngle, NeverReturnsPlusPiForValuesJustBelowMinusPi) {
  for (double eps : {1e-17, 1e-16, 1e-15, 1e-12}) {
    const double w = wrap_angle(-kPi - eps);
    EXPECT_LT(w, kPi);
    EXPECT_GE(w, -kPi);
  }
}

TEST(WrapAngle, PreservesAngleModuloTwoPi) {
  for (double a = -20.0; a <= 20.0; a += 0.37) {
    const double w = wrap_angle(a);
    EXPECT_GE(w, -kPi);
    EXPECT_LT(w, kPi);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12);
  }
}

TEST(Clip, IsMinOfMaxEvenForInvertedBounds) {
  EXPECT_EQ(clip(5.0, 0.0, 1.0), 1.0);
  EXPECT_EQ(clip(-5.0, 0.0, 1.0), 0.0);
  EXPECT_EQ(clip(0.5, 0.0, 1.0), 0.5);
  EXPECT_EQ(clip(0.0, 0.0, 1.0), 0.0);
  EXPECT_EQ(clip(1.0, 0.0, 1.0), 1.0);
  // min(max(x, lo), hi): with lo > hi the upper bound wins.
  EXPECT_EQ(clip(0.5, 2.0, 1.0), 1.0);
}

}  // namespace
}  // namespace trajfuse
