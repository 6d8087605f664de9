// The stress study's statistics (studies/stress_stats.hpp), against values
// derived by hand or properties the estimators must have.
#include <gtest/gtest.h>

#include <cmath>

#include "studies/stress_stats.hpp"

namespace trajfuse::sim {
namespace {

constexpr double kZ = 1.959963984540054;

// k = 0: centre z^2/2/(n+z^2) and half-width z sqrt(z^2/4)/(n+z^2) = z^2/2/(n+z^2),
// so the interval is [0, z^2/(n+z^2)] = [0, 3.841459/23.841459] = [0, 0.161125].
TEST(WilsonInterval, NoSuccessesSpansZeroToZSquaredOverNPlusZSquared) {
  const RateInterval r = wilson_interval(0, 20);
  EXPECT_EQ(r.rate, 0.0);
  EXPECT_NEAR(r.low, 0.0, 1e-12);
  EXPECT_NEAR(r.high, 3.841458820694124 / 23.841458820694124, 1e-12);
  EXPECT_NEAR(r.high, 0.161125, 1e-6);
}

// k = n/2: the interval is symmetric about 1/2, and its ends solve Wilson's
// defining quadratic (p - k/n)^2 = z^2 p (1 - p) / n.
TEST(WilsonInterval, EndsSolveTheScoreEquation) {
  for (const auto& [k, n] : std::vector<std::pair<int, int>>{{10, 20}, {3, 7}, {1, 4}, {19, 20}}) {
    const RateInterval r = wilson_interval(k, n);
    const double ph = static_cast<double>(k) / n;
    for (double p : {r.low, r.high}) {
      EXPECT_NEAR((p - ph) * (p - ph), kZ * kZ * p * (1 - p) / n, 1e-12) << k << "/" << n;
    }
    EXPECT_LT(r.low, ph);
    EXPECT_GT(r.high, ph);
  }
  const RateInterval half = wilson_interval(10, 20);
  EXPECT_NEAR(half.low + half.high, 1.0, 1e-12);
  EXPECT_EQ(wilson_interval(0, 0).high, 1.0);  // no runs: nothing known
}

// rates 0, .2, .4, .8, 1 cross 0.5 between positions 2 (.4) and 3 (.8):
// 2 + (0.5 - 0.4) / (0.8 - 0.4) = 2.25; on levels 2, 4, ..., 10 that is 6 + 0.25 * 2 = 6.5.
TEST(RateCrossing, InterpolatesLinearlyBetweenTheLevelsAroundTheCrossing) {
  const Crossing c = rate_crossing({0.0, 0.2, 0.4, 0.8, 1.0});
  EXPECT_EQ(c.censored, "none");
  EXPECT_NEAR(c.position, 2.25, 1e-12);
  EXPECT_NEAR(*position_value({2, 4, 6, 8, 10}, c.position), 6.5, 1e-12);
  // Levels that decrease (a gap that shrinks) interpolate the same way: 8 - 0.25 * 2.
  EXPECT_NEAR(*position_value({12, 10, 8, 6, 4}, c.position), 7.5, 1e-12);
  // Exactly 50 % at a level is that level.
  EXPECT_NEAR(rate_crossing({0.0, 0.5, 1.0}).position, 1.0, 1e-12);
}

TEST(RateCrossing, CensoredEndsAreNamed) {
  const Crossing below = rate_crossing({0.6, 0.9, 1.0});
  EXPECT_EQ(below.censored, "below");
  EXPECT_EQ(below.position, 0.0);
  const Crossing above = rate_crossing({0.0, 0.1, 0.45});
  EXPECT_EQ(above.censored, "above");
  EXPECT_EQ(above.position, 3.0);
  EXPECT_FALSE(position_value({1, 2, 3}, above.position).has_value());
}

// Every seed behaves alike: every resample is the full sample, so the
// interval collapses onto the estimate (here 1 + (0.5 - 0) / (1 - 0) = 1.5).
TEST(CriticalDifficulty, IdenticalSeedsGiveAPointInterval) {
  const std::vector<std::vector<int>> collided = {{0, 0, 0, 0}, {0, 0, 0, 0}, {1, 1, 1, 1}, {1, 1, 1, 1}};
  const CriticalDifficulty c = critical_difficulty(collided, 200, 7, 0.95);
  EXPECT_NEAR(c.estimate.position, 1.5, 1e-12);
  EXPECT_NEAR(c.low, 1.5, 1e-12);
  EXPECT_NEAR(c.high, 1.5, 1e-12);
  EXPECT_EQ(c.seeds, 4);
}

TEST(CriticalDifficulty, IntervalCoversTheEstimateAndIsSeeded) {
  const std::vector<std::vector<int>> collided = {
      {0, 0, 0, 0, 1, 0, 0, 0}, {0, 1, 0, 0, 1, 0, 1, 0}, {1, 1, 0, 1, 1, 0, 1, 0}, {1, 1, 1, 1, 1, 1, 1, 0}};
  const CriticalDifficulty a = critical_difficulty(collided, 500, 3, 0.95);
  const CriticalDifficulty b = critical_difficulty(collided, 500, 3, 0.95);
  EXPECT_LE(a.low, a.estimate.position);
  EXPECT_GE(a.high, a.estimate.position);
  EXPECT_LT(a.low, a.high);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
}

TEST(PairedCritical, AVariantAgainstItselfIsNoDifferenceAndAWorseOneIsWorse) {
  const std::vector<std::vector<int>> mid = {{0, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  const auto same = paired_critical_difference(mid, mid, 300, 1, 0.95);
  ASSERT_TRUE(same.has_value());
  EXPECT_EQ(same->estimate, 0.0);
  EXPECT_EQ(critical_verdict(*same), "no difference");
  const std::vector<std::vector<int>> always = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};  // position 0
  const std::vector<std::vector<int>> never = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};   // position 3
  const auto worse = paired_critical_difference(always, never, 300, 1, 0.95);
  EXPECT_EQ(worse->estimate, -3.0);
  EXPECT_EQ(critical_verdict(*worse), "worse");
  EXPECT_EQ(critical_verdict(*paired_critical_difference(never, always, 300, 1, 0.95)), "better");
}

}  // namespace
}  // namespace trajfuse::sim
