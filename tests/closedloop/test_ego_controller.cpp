// The ego controller on hand-built situations (closedloop/ego_controller.hpp). The
// expected numbers are worked out by hand in the comments, from the nominal
// law and the footprint rule (method.md 10), not taken from the code.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "closedloop/closed_loop_config.hpp"
#include "closedloop/ego_controller.hpp"
#include "tests/closedloop/ego_fixtures.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse::sim {
namespace {

PlannerConfig planner(double desired) {
  PlannerConfig p;
  p.desired_speed = desired;
  return p;
}

using test_fixtures::ego_at_origin;

EgoPath straight_path() { return EgoPath({Point2(0, 0), Point2(200, 0)}); }

// Another vehicle standing still at (x, 0): its predicted future repeats its position.
struct Standing {
  std::vector<Point2> steps;
  FootprintPath path;
  explicit Standing(double x) : steps(6, Point2(x, 0.0)) {
    path = FootprintPath{Point2(x, 0.0), 0.0, steps, 4.5, 1.8};
  }
};

TEST(EgoController, FreeRoadAcceleratesToTheDesiredSpeed) {
  const EgoController c(planner(20.0), WarningConfig{}, 0.5, 0.1);
  const EgoSituation s = ego_at_origin(10.0);
  // gain 1/s x (20 - 10) = 10 m/s^2, clamped at max_accel 2.
  EXPECT_DOUBLE_EQ(c.nominal_accel(10.0, s, 0.0), 2.0);
  EXPECT_DOUBLE_EQ(c.nominal_accel(19.5, s, 0.0), 0.5);
  EXPECT_DOUBLE_EQ(c.nominal_accel(20.0, s, 0.0), 0.0);
  double v = 10.0;
  for (int i = 0; i < 200; ++i) v = c.command_speed(v, c.nominal_accel(v, s, 0.0));
  EXPECT_NEAR(v, 20.0, 1e-3);
  EXPECT_LE(v, 20.0 + 1e-12);  // never overshoots
  // No one around: the decision is the nominal law, no warning.
  const EgoDecision d = c.decide(s, straight_path(), {});
  EXPECT_DOUBLE_EQ(d.chosen_accel, 2.0);
  EXPECT_FALSE(d.warning);
  EXPECT_EQ(d.conflict_step, 0);
  // Plan at 2 m/s^2 from 10 m/s, Euler steps of 0.1 s: after 5 steps
  // 0.1 x (10.2 + 10.4 + 10.6 + 10.8 + 11.0) = 5.3 m.
  ASSERT_EQ(d.nominal_plan.size(), 6u);
  EXPECT_NEAR(d.nominal_plan[0].x(), 5.3, 1e-12);
}

TEST(EgoController, RedSignalAt30mStopsBeforeTheLine) {
  const EgoController c(planner(10.0), WarningConfig{}, 0.5, 0.1);
  EgoSituation s = ego_at_origin(10.0);
  s.signal = {true, 30.0, 'r'};
  // d = 30 - stop margin 1 = 29 m: v^2 / 2d = 100 / 58 = 1.724 >= comfort/2 -> brake.
  bool stopping = false;
  EXPECT_NEAR(c.nominal_accel(10.0, s, 0.0, &stopping), -100.0 / 58.0, 1e-12);
  EXPECT_TRUE(stopping);
  double v = 10.0, travelled = 0.0;
  for (int i = 0; i < 300; ++i) {
    v = c.command_speed(v, c.nominal_accel(v, s, travelled));
    travelled += 0.1 * v;
  }
  EXPECT_EQ(v, 0.0);
  EXPECT_LT(travelled, 30.0);   // the front never crosses the line
  EXPECT_GT(travelled, 27.5);   // and it stops close to it
  // Green: no stop.
  s.signal.state = 'G';
  EXPECT_DOUBLE_EQ(c.nominal_accel(10.0, s, 0.0, &stopping), 0.0);
  EXPECT_FALSE(stopping);
}

TEST(EgoController, PredictedConflictChoosesASlowerAcceleration) {
  const EgoController c(planner(10.0), WarningConfig{}, 0.5, 0.1);
  const EgoSituation s = ego_at_origin(10.0);
  // Boxes overlap along x when centres are closer than 2 x (2.25 + 0.3) = 5.1 m.
  // At 10 m/s the ego is at 30 m at tick 6: 4 m from a car standing at 34 m
  // (tick 5: 25 m, 9 m away) -> first conflict at step 6 (3 s: a warning).
  const Standing other(34.0);
  const FootprintPath others[] = {other.path};
  const EgoDecision d = c.decide(s, straight_path(), others);
  EXPECT_EQ(d.conflict_step, 6);
  EXPECT_TRUE(d.warning);
  // Cap -1: 30 steps of 0.1 s, v_n = 10 - 0.1 n, travelled = 30 - 0.01 x 465 = 25.35 m,
  // 8.65 m short of the other: free. Nothing milder below the nominal 0 exists.
  EXPECT_DOUBLE_EQ(d.accel_cap, -1.0);
  EXPECT_DOUBLE_EQ(d.chosen_accel, -1.0);
  EXPECT_NEAR(d.chosen_plan.back().x(), 25.35, 1e-9);
}

TEST(EgoController, WarningWithNothingMilderBrakesAtTheEmergencyDeceleration) {
  const EgoController c(planner(10.0), WarningConfig{}, 0.5, 0.1);
  const EgoSituation s = ego_at_origin(10.0);
  // Other at 12.5 m; free needs travelled < 12.5 - 5.1 = 7.4 m.
  // -6: v_n = 10 - 0.6 n, 16 steps moving: 0.1 x (160 - 0.6 x 136) = 7.84 m -> conflict.
  // -8: v_n = 10 - 0.8 n, 12 steps moving: 0.1 x (120 - 0.8 x 78) = 5.76 m -> free.
  const Standing other(12.5);
  const FootprintPath others[] = {other.path};
  const EgoDecision d = c.decide(s, straight_path(), others);
  EXPECT_EQ(d.conflict_step, 2);  // 10 m at 1 s, 2.5 m from the other
  EXPECT_TRUE(d.warning);
  EXPECT_DOUBLE_EQ(d.chosen_accel, -8.0);
  EXPECT_NEAR(d.chosen_plan.back().x(), 5.76, 1e-9);
  // Too close for anything: still the emergency deceleration (the latest conflict, harder braking on ties).
  const Standing close(8.0);
  const FootprintPath near_others[] = {close.path};
  EXPECT_DOUBLE_EQ(c.decide(s, straight_path(), near_others).chosen_accel, -8.0);
}

TEST(EgoController, VehiclesBehindAreNotPlannedAgainst) {
  const EgoController c(planner(10.0), WarningConfig{}, 0.5, 0.1);
  const EgoSituation s = ego_at_origin(10.0);
  // A faster car 10 m behind, predicted to drive through the ego: braking
  // cannot help, so the ego keeps its nominal plan.
  std::vector<Point2> steps;
  for (int k = 1; k <= 6; ++k) steps.emplace_back(-10.0 + 15.0 * 0.5 * k, 0.0);
  const FootprintPath behind{Point2(-10.0, 0.0), 0.0, steps, 4.5, 1.8};
  const FootprintPath others[] = {behind};
  const EgoDecision d = c.decide(s, straight_path(), others);
  EXPECT_EQ(d.conflict_step, 0);
  EXPECT_DOUBLE_EQ(d.chosen_accel, 0.0);
}

TEST(EgoController, PlanFollowsTheRouteAroundACorner) {
  const EgoController c(planner(10.0), WarningConfig{}, 0.5, 0.1);
  const EgoSituation s = ego_at_origin(10.0);
  // 20 m east, then north: at 10 m/s tick 3 is at 15 m (east), tick 6 at 30 m: 10 m north of the corner.
  const EgoPath path({Point2(0, 0), Point2(20, 0), Point2(20, 100)});
  const auto p = c.plan(s, path, std::numeric_limits<double>::infinity());
  EXPECT_NEAR(p[2].x(), 15.0, 1e-9);
  EXPECT_NEAR(p[2].y(), 0.0, 1e-9);
  EXPECT_NEAR(p[5].x(), 20.0, 1e-9);
  EXPECT_NEAR(p[5].y(), 10.0, 1e-9);
  double h = 0.0;
  path.at(25.0, &h);
  EXPECT_NEAR(h, M_PI / 2, 1e-12);
}

TEST(EgoController, SignalStopThresholdsComeFromThePlannerConfig) {
  // Red at 30 m, 10 m/s = desired: d = 30 - 1 = 29 m, v^2 / 2d = 1.724 m/s^2.
  EgoSituation s = ego_at_origin(10.0);
  s.signal = {true, 30.0, 'r'};
  PlannerConfig p = planner(10.0);
  bool stopping = false;
  // 1.724 >= 0.5 x 3 = 1.5: brakes at the default fraction.
  EXPECT_NEAR(EgoController(p, WarningConfig{}, 0.5, 0.1).nominal_accel(10.0, s, 0.0, &stopping), -100.0 / 58.0, 1e-12);
  EXPECT_TRUE(stopping);
  // 1.724 < 0.6 x 3 = 1.8: not yet worth braking, speed tracking (0 at the desired speed).
  p.signal_brake_fraction = 0.6;
  EXPECT_EQ(EgoController(p, WarningConfig{}, 0.5, 0.1).nominal_accel(10.0, s, 0.0, &stopping), 0.0);
  EXPECT_FALSE(stopping);

  // 1 m/s, the line 1.5 m ahead: d = 0.5 m. Outside the default 0.2 m stand
  // distance: 1 / (2 x 0.5) = 1 < 1.5, no braking; tracking gives min(1 x 9, 2) = 2.
  // Within a 0.6 m stand distance the ego stands: -min(1 / 0.1, 8) = -8.
  PlannerConfig q = planner(10.0);
  s.speed = 1.0;
  s.signal = {true, 1.5, 'r'};
  EXPECT_EQ(EgoController(q, WarningConfig{}, 0.5, 0.1).nominal_accel(1.0, s, 0.0), 2.0);
  q.stand_distance = 0.6;
  EXPECT_EQ(EgoController(q, WarningConfig{}, 0.5, 0.1).nominal_accel(1.0, s, 0.0), -8.0);

  // The line 0.7 m behind the front: passed for the default 0.5 m margin
  // (tracking, 0 at 10 m/s); with a 1 m margin still a line to stand at:
  // -min(10 / 0.1, 8) = -8.
  PlannerConfig m = planner(10.0);
  s.speed = 10.0;
  s.signal = {true, -0.7, 'r'};
  EXPECT_EQ(EgoController(m, WarningConfig{}, 0.5, 0.1).nominal_accel(10.0, s, 0.0), 0.0);
  m.signal_passed_margin = 1.0;
  EXPECT_EQ(EgoController(m, WarningConfig{}, 0.5, 0.1).nominal_accel(10.0, s, 0.0), -8.0);
}

TEST(ClosedLoopConfig, FileStatesExactlyTheDefaults) {
  // Named objects, not temporaries: g++ 12 -O2 warns (maybe-uninitialized) on the temporaries' vectors.
  const ClosedLoopConfig defaults;
  const ClosedLoopConfig file = load_closed_loop_config(test::source_dir() + "/configs/closed_loop.yaml");
  const ClosedLoopConfig empty = load_closed_loop_config("");
  const std::string expected = dump_json(closed_loop_config_to_json(defaults));
  EXPECT_EQ(dump_json(closed_loop_config_to_json(file)), expected);
  EXPECT_EQ(dump_json(closed_loop_config_to_json(empty)), expected);
  // The SSM exceptions are read as lists of scenario names.
  const ClosedLoopConfig lists =
      closed_loop_config_from_yaml("sumo: {ssm_without_pet: [a, b], ssm_off: []}\n", "c.yaml");
  EXPECT_EQ(lists.ssm_without_pet, (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(lists.ssm_off.empty());
}

TEST(ClosedLoopConfig, UnknownKeyAndBadValuesAreErrorsNamingTheKey) {
  auto error_of = [](const std::string& text) {
    try {
      closed_loop_config_from_yaml(text, "c.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string unknown = error_of("planner:\n  desired_sped: 3\n");
  EXPECT_NE(unknown.find("c.yaml:2"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("planner.desired_sped"), std::string::npos) << unknown;
  EXPECT_NE(error_of("tick: 0.25\ncontrol_step: 0.1\n").find("'tick'"), std::string::npos);
  EXPECT_NE(error_of("planner: {accel_set: [-12]}\n").find("planner.accel_set"), std::string::npos);
  EXPECT_NE(error_of("warnings: {warn_ttc: -1}\n").find("warn_ttc"), std::string::npos);
  EXPECT_NE(error_of("planner: {signal_brake_fraction: 1.5}\n").find("planner.signal_brake_fraction"),
            std::string::npos);
}

}  // namespace
}  // namespace trajfuse::sim

namespace trajfuse::sim {
namespace {

// A car crossing the ego's path at 20 m/s (along +y at x = 12.5, at y = 0 at
// t = 1.25 s) is clear of the ego's footprint at both ticks around the
// crossing (t = 1.0: y = -5, t = 1.5: y = +5; boxes 2.55 x 1.2 half extents
// with the margin), so the tick check of method.md 10 sees no conflict and
// raises no warning. It is in the ego's strip while |y| <= 3.75, i.e. for
// t in [1.0625, 1.4375], where the ego at 10 m/s is at x = 10.6 .. 14.4,
// well inside x = 12.5 +- (1.2 + 2.55).
TEST(EgoController, ACarCrossingBetweenTwoTicksIsPlannedAgainst) {
  std::vector<Point2> steps;
  for (int k = 1; k <= 6; ++k) steps.emplace_back(12.5, 20.0 * (0.5 * k - 1.25));
  const FootprintPath crossing{Point2(12.5, -25.0), M_PI / 2, steps, 4.5, 1.8};
  const FootprintPath others[] = {crossing};
  const EgoSituation s = ego_at_origin(10.0);

  PlannerConfig ticks_only = planner(10.0);
  ticks_only.check_substeps = 1;
  const EgoDecision blind = EgoController(ticks_only, WarningConfig{}, 0.5, 0.1).decide(s, straight_path(), others);
  EXPECT_EQ(blind.conflict_step, 0);
  EXPECT_DOUBLE_EQ(blind.chosen_accel, 0.0);  // drives into it

  PlannerConfig fine = planner(10.0);
  fine.check_substeps = 5;
  const EgoDecision d = EgoController(fine, WarningConfig{}, 0.5, 0.1).decide(s, straight_path(), others);
  EXPECT_EQ(d.conflict_step, 0);  // the warning still follows the ticks
  EXPECT_FALSE(d.warning);
  // Free needs the ego's centre at x <= 12.5 - 3.75 = 8.75 until t = 1.4375.
  // Travelled with cap a (v_n = 10 - 0.1 a n, 0.1 s steps): tick 2 (n = 10)
  // 0.1 (100 - 5.5 a), tick 3 (n = 15) 0.1 (150 - 12 a); at t = 1.2 and 1.3
  // (sub-steps 2 and 3 of tick 3, where |y| = 1) interpolated between them.
  // a = 4: 7.8 and 10.2 m -> 8.76 m at t = 1.2: conflict.
  // a = 6: 6.7 and 7.8 m -> at most 7.8 m: free. So the first free cap is -6.
  EXPECT_DOUBLE_EQ(d.chosen_accel, -6.0);
}

}  // namespace
}  // namespace trajfuse::sim
