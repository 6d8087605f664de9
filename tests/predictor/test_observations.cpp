#include <gtest/gtest.h>

#include <vector>

#include "predictor/observations.hpp"

namespace trajfuse {
namespace {

Observations build(const std::vector<Point2>& h, const PredictorConfig& c = {}) {
  Observations obs;
  build_observations(h, c, obs);
  return obs;
}

TEST(Observations, HeadingFillRulesOfSectionTwo) {
  // Steps: 0 m, 0.05 m (both too short), north 1 m, east 1 m, 0 m, 0.05 m, north 1 m.
  const std::vector<Point2> h = {{0, 0}, {0, 0}, {0, 0.05}, {0, 1.05},
                                 {1, 1.05}, {1, 1.05}, {1, 1.1}, {1, 2.1}};
  const Observations obs = build(h);
  const double north = kPi / 2;
  // Leading undefined headings take the first defined one (north).
  EXPECT_DOUBLE_EQ(obs.z[1][2], north);
  EXPECT_DOUBLE_EQ(obs.z[2][2], north);
  EXPECT_DOUBLE_EQ(obs.z[3][2], north);
  EXPECT_DOUBLE_EQ(obs.z[4][2], 0.0);
  // Later undefined ones carry the last defined one (east) forward.
  EXPECT_DOUBLE_EQ(obs.z[5][2], 0.0);
  EXPECT_DOUBLE_EQ(obs.z[6][2], 0.0);
  EXPECT_DOUBLE_EQ(obs.z[7][2], north);
  // Index 0 copies index 1.
  EXPECT_DOUBLE_EQ(obs.z[0][2], obs.z[1][2]);
  EXPECT_DOUBLE_EQ(obs.z[0][3], obs.z[1][3]);
}

TEST(Observations, SpeedsAccelerationsAndTurnRatesFromDifferences) {
  const std::vector<Point2> h = {{0, 0}, {0, 0}, {0, 0.05}, {0, 1.05},
                                 {1, 1.05}, {1, 1.05}, {1, 1.1}, {1, 2.1}};
  const Observations obs = build(h);
  const double v[] = {0, 0, 0.1, 2, 2, 0, 0.1, 2};  // |d_i| / 0.5
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(obs.z[i][3], v[i], 1e-12) << i;
  EXPECT_DOUBLE_EQ(obs.u[0][0], 0.0);
  EXPECT_DOUBLE_EQ(obs.u[0][1], 0.0);
  EXPECT_NEAR(obs.u[3][0], (2.0 - 0.1) / 0.5, 1e-12);
  EXPECT_NEAR(obs.u[5][0], (0.0 - 2.0) / 0.5, 1e-12);
  // A quarter turn in one step is -pi rad/s, clipped to -omega_max = -1.
  EXPECT_DOUBLE_EQ(obs.u[4][1], -1.0);
  EXPECT_DOUBLE_EQ(obs.u[7][1], 1.0);
  EXPECT_DOUBLE_EQ(obs.u[5][1], 0.0);
  for (int i = 0; i < 8; ++i) {
    EXPECT_DOUBLE_EQ(obs.z[i][0], h[i].x());
    EXPECT_DOUBLE_EQ(obs.z[i][1], h[i].y());
  }
}

TEST(Observations, NoDefinedHeadingMeansHeadingZero) {
  const std::vector<Point2> h(8, Point2(3, 4));
  const Observations obs = build(h);
  for (int i = 0; i < 8; ++i) {
    EXPECT_DOUBLE_EQ(obs.z[i][2], 0.0);
    EXPECT_DOUBLE_EQ(obs.z[i][3], 0.0);
    EXPECT_DOUBLE_EQ(obs.u[i][0], 0.0);
    EXPECT_DOUBLE_EQ(obs.u[i][1], 0.0);
  }
}

TEST(Observations, SpeedIsClippedBeforeDifferencing) {
  // 5 m steps (10 m/s) then 25 m steps (50 m/s, clipped to 40).
  const std::vector<Point2> h = {{0, 0}, {5, 0}, {10, 0}, {15, 0}, {40, 0}, {65, 0}, {90, 0}, {115, 0}};
  const Observations obs = build(h);
  EXPECT_DOUBLE_EQ(obs.z[4][3], 40.0);
  EXPECT_DOUBLE_EQ(obs.z[7][3], 40.0);
  // (40 - 10) / 0.5 = 60 m/s^2, clipped to a_max = 4.
  EXPECT_DOUBLE_EQ(obs.u[4][0], 4.0);
  EXPECT_DOUBLE_EQ(obs.u[5][0], 0.0);
}

TEST(Observations, HeadingDifferencesWrapAcrossMinusPi) {
  // Heading just below +pi, then just above -pi: a small left turn, not a full spin.
  const double a1 = kPi - 0.05, a2 = -kPi + 0.05;
  std::vector<Point2> h = {{0, 0}};
  for (int i = 0; i < 4; ++i) h.push_back(h.back() + Point2(std::cos(a1), std::sin(a1)) * 5.0);
  for (int i = 0; i < 3; ++i) h.push_back(h.back() + Point2(std::cos(a2), std::sin(a2)) * 5.0);
  const Observations obs = build(h);
  EXPECT_NEAR(obs.u[5][1], 0.1 / 0.5, 1e-9);
}

}  // namespace
}  // namespace trajfuse
