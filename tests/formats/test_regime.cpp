// label_regime (method.md section 9) on hand-built histories and futures.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "formats/regime.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {
namespace {

// n points starting at `start`, each `step` apart along the heading `psi`.
std::vector<Point2> line(Point2 start, double step, double psi, int n) {
  std::vector<Point2> out;
  for (int i = 0; i < n; ++i) out.push_back(start + i * step * Point2(std::cos(psi), std::sin(psi)));
  return out;
}

// Future points after `now`, speeds v_1..v_6 along the heading psi.
std::vector<Point2> future(Point2 now, std::vector<double> speeds, double psi, double dt = 0.5) {
  std::vector<Point2> out;
  for (double v : speeds) {
    now += v * dt * Point2(std::cos(psi), std::sin(psi));
    out.push_back(now);
  }
  return out;
}

const std::vector<Point2> kCruise = line({0, 0}, 5.0, 0.0, 8);  // 10 m/s along +x

TEST(Regime, ConstantSpeedStraightIsCv) {
  EXPECT_EQ(label_regime(kCruise, future(kCruise.back(), {10, 10, 10, 10, 10, 10}, 0.0), 0.5), Regime::kCv);
}

TEST(Regime, SpeedGainAtTheThresholdIsAccel) {
  // v_end - v_now = 1.5 m/s over T dt = 3 s: exactly 0.5 m/s^2, which counts.
  EXPECT_EQ(label_regime(kCruise, future(kCruise.back(), {10, 10, 10, 10, 10, 11.5}, 0.0), 0.5),
            Regime::kAccel);
  EXPECT_EQ(label_regime(kCruise, future(kCruise.back(), {10, 10, 10, 10, 10, 11.4}, 0.0), 0.5),
            Regime::kCv);
}

TEST(Regime, SpeedLossIsDecel) {
  EXPECT_EQ(label_regime(kCruise, future(kCruise.back(), {9, 8, 7, 6, 5, 4}, 0.0), 0.5), Regime::kDecel);
}

TEST(Regime, HeadingGainAboveThresholdIsLeftAndLossIsRight) {
  // Last future segment points 0.3 rad off the current heading.
  EXPECT_EQ(label_regime(kCruise, future(kCruise.back(), {10, 10, 10, 10, 10, 10}, 0.3), 0.5), Regime::kLeft);
  EXPECT_EQ(label_regime(kCruise, future(kCruise.back(), {10, 10, 10, 10, 10, 10}, -0.3), 0.5), Regime::kRight);
  // 0.2 rad is below 0.26: not a turn.
  EXPECT_EQ(label_regime(kCruise, future(kCruise.back(), {10, 10, 10, 10, 10, 10}, 0.2), 0.5), Regime::kCv);
}

TEST(Regime, TurnWinsOverSpeedChange) {
  EXPECT_EQ(label_regime(kCruise, future(kCruise.back(), {8, 6, 4, 3, 2, 2}, 1.0), 0.5), Regime::kLeft);
}

TEST(Regime, HeadingWrapsAcrossPi) {
  // Driving at +3.0 rad, ending at -3.0 rad: dpsi = wrap(-6.0) = +0.283 (left).
  const auto h = line({0, 0}, 5.0, 3.0, 8);
  EXPECT_EQ(label_regime(h, future(h.back(), {10, 10, 10, 10, 10, 10}, -3.0), 0.5), Regime::kLeft);
}

TEST(Regime, StandingStillIsStationary) {
  const std::vector<Point2> still(8, Point2(3, 4));
  EXPECT_EQ(label_regime(still, std::vector<Point2>(6, Point2(3, 4)), 0.5), Regime::kStationary);
  // Creeping at 0.4 m/s now and at the end: still stationary (both < 0.5).
  const auto creep = line({0, 0}, 0.2, 0.0, 8);
  EXPECT_EQ(label_regime(creep, future(creep.back(), {0.4, 0.4, 0.4, 0.4, 0.4, 0.4}, 1.5), 0.5),
            Regime::kStationary);
}

TEST(Regime, StartingFromRestWithoutHeadingIsAccelNotTurn) {
  // No history segment reaches min_heading_step: dpsi = 0 whatever the future heading.
  const std::vector<Point2> still(8, Point2(0, 0));
  EXPECT_EQ(label_regime(still, future({0, 0}, {1, 2, 3, 4, 5, 6}, 1.2), 0.5), Regime::kAccel);
}

TEST(Regime, ThresholdsComeFromTheConfig) {
  RegimeConfig c;
  c.turn_threshold = 0.35;
  EXPECT_EQ(label_regime(kCruise, future(kCruise.back(), {10, 10, 10, 10, 10, 10}, 0.3), 0.5, c), Regime::kCv);
  c.accel_threshold = 2.5;  // the speed loss below is exactly 2 m/s^2
  EXPECT_EQ(label_regime(kCruise, future(kCruise.back(), {9, 8, 7, 6, 5, 4}, 0.0), 0.5, c), Regime::kCv);
}

TEST(Regime, NamesRoundTripAndUnknownNamesAreInputErrors) {
  for (int r = 0; r < kNumRegimes; ++r) {
    EXPECT_EQ(regime_from_name(regime_name(static_cast<Regime>(r))), static_cast<Regime>(r));
  }
  EXPECT_THROW(regime_from_name("braking"), InputError);
}

}  // namespace
}  // namespace trajfuse
