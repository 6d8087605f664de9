// The stressors' random numbers (sim/rng.hpp): reproducible and with the
// distributions they claim.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/rng.hpp"
#include "sim/stressors.hpp"

namespace trajfuse::sim {
namespace {

TEST(Rng, SameSeedSameSequenceOtherSeedOtherSequence) {
  Rng a(11), b(11), c(12);
  int same = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    same += x == c.uniform();
  }
  EXPECT_EQ(same, 0);
}

TEST(Rng, UniformStaysInItsIntervalWithTheRightMean) {
  Rng r(3);
  double sum = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x = r.uniform(2.0, 5.0);
    ASSERT_GE(x, 2.0);
    ASSERT_LT(x, 5.0);
    sum += x;
  }
  // Mean 3.5, standard error sqrt(0.75 / n) = 0.006.
  EXPECT_NEAR(sum / n, 3.5, 0.03);
}

TEST(Rng, PoissonCountsHaveMeanLambda) {
  Rng r(5);
  const double lambda = 0.3;
  long total = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) total += r.poisson(lambda);
  // Variance lambda: standard error sqrt(0.3 / n) = 0.004.
  EXPECT_NEAR(static_cast<double>(total) / n, lambda, 0.02);
  EXPECT_EQ(r.poisson(0.0), 0);
}

TEST(Rng, StableUnitDependsOnlyOnSeedSaltAndName) {
  EXPECT_EQ(stable_unit(1, "hard_braking", "veh3"), stable_unit(1, "hard_braking", "veh3"));
  EXPECT_NE(stable_unit(1, "hard_braking", "veh3"), stable_unit(2, "hard_braking", "veh3"));
  EXPECT_NE(stable_unit(1, "hard_braking", "veh3"), stable_unit(1, "cut_ins", "veh3"));
  int below = 0;
  for (int i = 0; i < 10000; ++i) below += stable_unit(9, "share", "v" + std::to_string(i)) < 0.25;
  EXPECT_NEAR(below / 10000.0, 0.25, 0.02);  // s.e. 0.004
}

TEST(SpeedModes, EachStressorTurnsOffExactlyTheCheckItNeeds) {
  // SUMO speed mode bits: 1 safe speed, 2 max accel, 4 max decel, 8 right of
  // way, 16 red lights, 32 = ignore right of way inside junctions.
  EXPECT_EQ(kSpeedModeDefault, 1 + 2 + 4 + 8 + 16);
  EXPECT_EQ(kSpeedModeNoDecelLimit, kSpeedModeDefault - 4);
  EXPECT_EQ(kSpeedModeNoAccelLimit, kSpeedModeDefault - 2);
  EXPECT_EQ(kSpeedModeIgnoreRightOfWay, 1 + 2 + 4 + 32);
  // Lane-change mode 1621 is SUMO's default; the cut-in sets bits 8-9 to 1 instead of 2.
  EXPECT_EQ(kLaneChangeModeCutIn, 1621 - 512 + 256);
}

}  // namespace
}  // namespace trajfuse::sim
