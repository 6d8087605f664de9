// The closed loop's pure steps (closedloop/closed_loop_tick.hpp), without
// SUMO: a tick decided on a hand-built world, one control step's command,
// the oracle's padding and the run's bookkeeping. Expected numbers are worked
// out by hand in the comments (nominal law, footprint rule of method.md 10).
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "closedloop/closed_loop_tick.hpp"
#include "tests/closedloop/ego_fixtures.hpp"

namespace trajfuse::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

EgoController controller(double desired) {
  PlannerConfig p;
  p.desired_speed = desired;
  return EgoController(p, WarningConfig{}, 0.5, 0.1);
}

using test_fixtures::ego_at_origin;

Sample standing_sample(const std::string& id, double x, double length, double width) {
  Sample s;
  s.id = id + "/sample";
  s.agent = id + "#0";
  s.history.assign(8, Point2(x, 0.0));
  s.length = length;
  s.width = width;
  return s;
}

OnlinePrediction standing_prediction(double x) {
  OnlinePrediction p;
  p.future.resize(6, 2);
  for (int k = 0; k < 6; ++k) p.future.row(k) = Point2(x, 0.0).transpose();
  return p;
}

TEST(ClosedLoopTick, HistorySourceFollowsTheHistoryLength) {
  // online_chain.hpp: H points full, 3..H-1 ekf_short, 2 cv_short, 1 standstill.
  EXPECT_EQ(history_source(8, 8), OnlinePrediction::Source::full);
  EXPECT_EQ(history_source(7, 8), OnlinePrediction::Source::ekf_short);
  EXPECT_EQ(history_source(3, 8), OnlinePrediction::Source::ekf_short);
  EXPECT_EQ(history_source(2, 8), OnlinePrediction::Source::cv_short);
  EXPECT_EQ(history_source(1, 8), OnlinePrediction::Source::standstill);
}

TEST(ClosedLoopTick, OraclePredictionHoldsAShortFutureAtItsLastPoint) {
  Sample s = standing_sample("car", 0.0, 4.5, 1.8);
  s.history.resize(5);
  std::vector<Point2> steps = {Point2(1, 0), Point2(2, 0)};
  const OnlinePrediction p = oracle_prediction(s, steps, 8, 6);
  EXPECT_EQ(p.id, "car/sample");
  EXPECT_EQ(p.history_points, 5);
  EXPECT_EQ(p.source, OnlinePrediction::Source::ekf_short);
  ASSERT_EQ(p.future.rows(), 6);
  EXPECT_EQ(p.future(1, 0), 2.0);
  for (int k = 2; k < 6; ++k) EXPECT_EQ(p.future(k, 0), 2.0) << k;  // vanished: where it was last seen
  ASSERT_EQ(steps.size(), 6u);  // the forecast is scored as padded
  EXPECT_EQ(steps.back().x(), 2.0);
}

TEST(ClosedLoopTick, OraclePredictionOfAVehicleNeverSeenAheadStandsStill) {
  const Sample s = standing_sample("car", 7.0, 4.5, 1.8);
  std::vector<Point2> steps;
  const OnlinePrediction p = oracle_prediction(s, steps, 8, 6);
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(p.future(k, 0), 7.0) << k;
    EXPECT_EQ(p.future(k, 1), 0.0) << k;
  }
}

TEST(ClosedLoopTick, AStandingCarAheadIsAWarnedPairAndTheEgoBrakes) {
  // Ego at 10 m/s = desired: nominal accel 0, plan x = 5, 10, ..., 30 (5 m a tick).
  // The car stands at x = 20 with the default size 4.5 x 1.8 (the sample has
  // none). With 0.3 m margin on every side the boxes touch when the centres
  // are closer than 2.55 + 2.55 = 5.1 m: at x = 15 (gap 5) first, tick 3;
  // 3 x 0.5 s = 1.5 s <= warn_ttc 3 s, a warning.
  const EgoController c = controller(10.0);
  TickWorld w;
  w.t_ms = 12500;
  w.ego = ego_at_origin(10.0);
  w.path = EgoPath({Point2(0, 0), Point2(200, 0)});
  w.samples = {standing_sample("car", 20.0, 0.0, 0.0)};
  w.agent_ids = {"car"};
  const std::vector<OnlinePrediction> predicted = {standing_prediction(20.0)};
  const TickOutcome out = decide_tick(c, WarningConfig{}, w, predicted);
  EXPECT_TRUE(out.decision.warning);
  EXPECT_EQ(out.decision.conflict_step, 3);
  EXPECT_LT(out.decision.accel_cap, 0.0);  // the planner brakes for it
  ASSERT_EQ(out.record.plan.size(), 6u);
  EXPECT_NEAR(out.record.plan[0].x(), 5.0, 1e-12);
  EXPECT_NEAR(out.record.plan[5].x(), 30.0, 1e-12);  // the nominal plan, not the chosen one
  EXPECT_EQ(out.record.t_ms, 12500);
  ASSERT_EQ(out.record.pairs.size(), 1u);
  const PairRecord& pr = out.record.pairs[0];
  EXPECT_EQ(pr.other, "car");
  EXPECT_EQ(pr.track, "car#0");
  EXPECT_EQ(pr.predicted_step, 3);
  EXPECT_DOUBLE_EQ(pr.distance, 20.0);
  EXPECT_DOUBLE_EQ(pr.length, 4.5);
  EXPECT_DOUBLE_EQ(pr.width, 1.8);
}

TEST(ClosedLoopTick, AFarCarIsRecordedWithoutConflict) {
  // At x = 60 the car stays more than 5.1 m ahead of the plan's x <= 30.
  const EgoController c = controller(10.0);
  TickWorld w;
  w.ego = ego_at_origin(10.0);
  w.path = EgoPath({Point2(0, 0), Point2(200, 0)});
  w.samples = {standing_sample("far", 60.0, 5.0, 2.0)};
  w.agent_ids = {"far"};
  const std::vector<OnlinePrediction> predicted = {standing_prediction(60.0)};
  const TickOutcome out = decide_tick(c, WarningConfig{}, w, predicted);
  EXPECT_FALSE(out.decision.warning);
  EXPECT_EQ(out.decision.accel_cap, kInf);
  ASSERT_EQ(out.record.pairs.size(), 1u);
  EXPECT_EQ(out.record.pairs[0].predicted_step, 0);
  EXPECT_DOUBLE_EQ(out.record.pairs[0].length, 5.0);  // the sample's own size
}

TEST(ClosedLoopTick, ControlCommandIsTheNominalLawUnderTheCapOrTheReplayedSpeed) {
  const EgoController c = controller(20.0);
  const EgoSituation s = ego_at_origin(10.0);
  // Nominal: 1/s x (20 - 10) = 10, clamped at max_accel 2; 10 + 2 x 0.1 = 10.2 m/s.
  const ControlCommand free = control_command(c, s, kInf);
  EXPECT_DOUBLE_EQ(free.nominal_accel, 2.0);
  EXPECT_DOUBLE_EQ(free.chosen_accel, 2.0);
  EXPECT_DOUBLE_EQ(free.commanded_speed, 10.2);
  EXPECT_FALSE(free.signal_stop);
  // Under a cap of -3: 10 - 3 x 0.1 = 9.7 m/s.
  const ControlCommand capped = control_command(c, s, -3.0);
  EXPECT_DOUBLE_EQ(capped.chosen_accel, -3.0);
  EXPECT_DOUBLE_EQ(capped.commanded_speed, 9.7);
  // A replayed command replaces the speed, the law's numbers stay for ego.csv.
  const ControlCommand replayed = control_command(c, s, -3.0, 7.5);
  EXPECT_DOUBLE_EQ(replayed.commanded_speed, 7.5);
  EXPECT_DOUBLE_EQ(replayed.chosen_accel, -3.0);
}

EgoRow row(std::int64_t t_ms, double accel) {
  EgoRow r;
  r.t_ms = t_ms;
  r.ego = "ego";
  r.accel = accel;
  return r;
}

TEST(ClosedLoopTick, RunBookKeepsOneCollisionPerPairAndMarksTheEgosOwn) {
  RunBook book("ego", -4.0);
  book.on_collision({1.0, "a", "b", "collision", "l0", 3.0, false});
  book.on_collision({1.5, "b", "a", "collision", "l0", 4.0, false});  // the same pair the other way round
  book.on_collision({2.0, "c", "ego", "collision", "l1", 5.0, false});
  ASSERT_EQ(book.log().collisions.size(), 2u);
  EXPECT_FALSE(book.log().collisions[0].involves_ego);
  EXPECT_TRUE(book.log().collisions[1].involves_ego);
  EXPECT_EQ(book.log().collisions[1].t, 2.0);
}

TEST(ClosedLoopTick, RunBookCountsHardBrakingEpisodesAndTheDistanceOfTheCurrentEgo) {
  RunBook book("ego", -4.0);
  book.on_ego_departed(1000);
  // Accelerations -1, -5, -6, -2, -4.5: below -4 twice in a row, then again: 2 episodes.
  const double accels[] = {-1.0, -5.0, -6.0, -2.0, -4.5};
  const double odometer[] = {100.0, 101.0, 103.0, 106.0, 112.0};
  for (int i = 0; i < 5; ++i) book.on_control_step(row(1000 + 100 * i, accels[i]), odometer[i]);
  EXPECT_EQ(book.log().hard_brakes, 2u);
  EXPECT_DOUBLE_EQ(book.log().ego_distance, 12.0);  // 112 - 100, from its first row
  EXPECT_DOUBLE_EQ(book.log().ego_time, 0.4);       // (1400 - 1000) ms
  // The ego enters again (after a removal): its own odometer starts over.
  book.on_ego_departed(5000);
  book.on_control_step(row(5000, 0.0), 3.0);
  book.on_control_step(row(5100, 0.0), 4.5);
  EXPECT_EQ(book.log().egos, 2u);
  EXPECT_DOUBLE_EQ(book.log().ego_distance, 1.5);
  EXPECT_DOUBLE_EQ(book.log().ego_time, 0.1);
  EXPECT_EQ(book.log().ego_rows.size(), 7u);
}

TEST(ClosedLoopTick, RunBookCountsThePredictedAgentsBySource) {
  RunBook book("ego", -4.0);
  TickRecord rec;
  rec.pairs.resize(3);
  std::vector<OnlinePrediction> predicted(3);
  predicted[1].source = OnlinePrediction::Source::cv_short;
  predicted[2].source = OnlinePrediction::Source::cv_short;
  book.on_tick(rec, predicted);
  EXPECT_EQ(book.log().sources[0], 1u);
  EXPECT_EQ(book.log().sources[2], 2u);
  EXPECT_EQ(book.log().ticks.size(), 1u);
}

// A track sampled every 0.5 s from `first_ms` to `last_ms`, moving along x at 10 m/s.
Track moving_track(const std::string& agent, std::int64_t first_ms, std::int64_t last_ms) {
  Track t;
  t.scene = "scene";
  t.agent = agent;
  for (std::int64_t ms = first_ms; ms <= last_ms; ms += 500) {
    TrackPoint p;
    p.t_ms = ms;
    p.x = 10.0 * static_cast<double>(ms) / 1000.0;
    t.points.push_back(p);
  }
  return t;
}

TEST(ClosedLoopTick, LiveSampleIdsFollowTheSamplesWhenANewVehicleHasNoObservationYet) {
  // "b#0" appeared at 4.0 s; with 0.5 s of latency it has no point at 3.5 s,
  // so it gets no sample. It is listed first: pairing ids with samples by
  // position would give a's sample b's id.
  const TrackSet tracks = {moving_track("a#0", 0, 4000), moving_track("b#0", 4000, 4000)};
  const std::vector<NearAgent> near = {{"b", "b#0"}, {"a", "a#0"}};
  WindowContext context;
  context.perception.latency = 0.5;
  TickWorld world;
  world.t_ms = 4000;
  gather_live_samples(world, tracks, near, WindowConfig{}, context);
  ASSERT_EQ(world.samples.size(), 1u);
  EXPECT_EQ(world.samples[0].agent, "a#0");
  EXPECT_EQ(world.agent_ids, std::vector<std::string>{"a"});
  // The history ends at the observation time, 3.5 s: x = 35 m.
  EXPECT_DOUBLE_EQ(world.samples[0].history.back().x(), 35.0);

  // Without latency both have a sample, in the order asked for.
  context.perception.latency = 0.0;
  gather_live_samples(world, tracks, near, WindowConfig{}, context);
  ASSERT_EQ(world.samples.size(), 2u);
  EXPECT_EQ(world.samples[0].agent, "b#0");
  EXPECT_EQ(world.agent_ids, (std::vector<std::string>{"b", "a"}));
}

}  // namespace
}  // namespace trajfuse::sim
