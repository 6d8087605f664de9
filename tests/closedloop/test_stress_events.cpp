// The scripted conflicts of the stress families (docs/stress.md), with real
// libsumo runs, each a `trajfuse closed-loop` subprocess (one simulation per
// process). What is checked is read from the run folder's tracks.csv and
// metrics.json: that the event happens as scripted, and that the family's
// difficulty key moves the outcome. The seeds and levels named were measured
// (docs/stress.md "Why the curves were flat", "Measured").
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "formats/csv.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

using test::TempDir;

constexpr double kPiTest = 3.14159265358979;

struct TrackRow {
  double t = 0, x = 0, y = 0, heading = 0, speed = 0, accel = 0;
  std::string lane;
};

// Every recorded row of one agent in tracks.csv, in time order (read by
// header name with the project's CSV reader).
std::vector<TrackRow> agent_rows(const std::string& tracks_csv, const std::string& agent) {
  const CsvTable table(tracks_csv, {"agent", "t", "x", "y", "heading", "speed", "accel", "lane"});
  std::vector<TrackRow> rows;
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table.text(i, "agent") != agent) continue;
    rows.push_back({table.number(i, "t"), table.number(i, "x"), table.number(i, "y"), table.number(i, "heading"),
                    table.number(i, "speed"), table.number(i, "accel"), table.text(i, "lane")});
  }
  return rows;
}

// Ticks at which `other` is in the ego's lane ahead of it.
int ticks_ahead_in_ego_lane(const std::string& tracks_csv) {
  std::map<double, TrackRow> ego;
  for (const auto& r : agent_rows(tracks_csv, "ego")) ego[r.t] = r;
  int n = 0;
  for (const auto& r : agent_rows(tracks_csv, "ego_conflict_0")) {
    const auto e = ego.find(r.t);
    if (e != ego.end() && e->second.lane == r.lane && r.x > e->second.x) ++n;
  }
  return n;
}

struct CliRun {
  int exit_code = -1;
  std::string err;
  nlohmann::json metrics;
};

CliRun closed_loop(const TempDir& dir, const std::string& scenario, int seed, const std::string& variant,
                const std::string& sets) {
  const auto r = test::run_cli("closed-loop --scenario " + test::scenario_file(scenario) + " --seeds " +
                               std::to_string(seed) + " --predictor " + variant + " --duration 25 --out " +
                               dir.path().string() + " --cache-dir " + test::test_cache_dir() + " --quiet " + sets);
  CliRun run{r.exit_code, r.err, nlohmann::json::object()};
  if (r.exit_code == 0) run.metrics = read_json_file(dir.file("metrics.json"));
  return run;
}

// free_approach in dense traffic (900 veh/h, the foresight controls'
// demand): on seed 10 a car in the approach lane holds the intruder back, so
// it never reaches its cut-in gap and the seed cannot collide at any
// difficulty; waiting for a free approach the cut-in happens (measured,
// docs/stress.md "Why the curves were flat").
TEST(StressEvents, AFreeApproachLetsTheCutInHappenWhereTrafficHeldItBack) {
  TempDir held, freed;
  const std::string dense = "--set traffic.demand=900 --set stressors.ego_events.0.free_approach=";
  const CliRun a = closed_loop(held, "stress_lead_brake", 10, "cv", dense + "false");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.metrics.at("ego_events").at("cut_in").get<int>(), 1);  // started ...
  EXPECT_EQ(ticks_ahead_in_ego_lane(held.file("tracks.csv")), 0);     // ... but never in the ego's lane
  EXPECT_EQ(a.metrics.at("collisions").get<int>(), 0);
  const CliRun b = closed_loop(freed, "stress_lead_brake", 10, "cv", dense + "true");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(b.metrics.at("ego_events").at("cut_in").get<int>(), 1);
  EXPECT_GE(ticks_ahead_in_ego_lane(freed.file("tracks.csv")), 4);
  EXPECT_GE(b.metrics.at("collisions").get<int>(), 1);  // cv at 9 m/s^2, as on every seed that gets the cut-in
}

// lead_brake: the braking deceleration decides. The leader's recorded speed
// falls at the scripted rate (2 Hz tracks: 0.5 s x 5 m/s^2 = 2.5 m/s per row
// while it brakes); cv collides at 4 m/s^2 and not at 2; ekf_mean, which
// extrapolates the deceleration, survives 4 m/s^2 (measured on seeds 1-12:
// cv 0 of 12 at 2, 12 of 12 at 3 and 4; ekf_mean 0 of 12 at 4, 2 at 6, 12 at 7.5).
TEST(StressEvents, LeadBrakeDecelerationMovesTheOutcome) {
  TempDir d5;
  const CliRun five = closed_loop(d5, "stress_lead_brake", 1, "oracle", "--set stressors.ego_events.0.brake_decel=5 --oracle-iterations 4");
  ASSERT_EQ(five.exit_code, 0) << five.err;
  EXPECT_EQ(five.metrics.at("collisions").get<int>(), 0);
  int braking_rows = 0;
  const auto rows = agent_rows(d5.file("tracks.csv"), "ego_conflict_0");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (std::abs(rows[i - 1].speed - rows[i].speed - 2.5) < 0.05) ++braking_rows;
  }
  EXPECT_GE(braking_rows, 8) << "5 s of braking at 5 m/s^2 are 9 or 10 rows 0.5 s apart";

  TempDir easy, cv4, ekf4;
  const CliRun e = closed_loop(easy, "stress_lead_brake", 1, "cv", "--set stressors.ego_events.0.brake_decel=2");
  const CliRun c = closed_loop(cv4, "stress_lead_brake", 1, "cv", "--set stressors.ego_events.0.brake_decel=4");
  const CliRun k = closed_loop(ekf4, "stress_lead_brake", 1, "ekf_mean", "--set stressors.ego_events.0.brake_decel=4");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  ASSERT_EQ(c.exit_code, 0) << c.err;
  ASSERT_EQ(k.exit_code, 0) << k.err;
  EXPECT_EQ(e.metrics.at("collisions").get<int>(), 0);
  EXPECT_GE(c.metrics.at("collisions").get<int>(), 1);
  EXPECT_EQ(k.metrics.at("collisions").get<int>(), 0);
  EXPECT_GE(ticks_ahead_in_ego_lane(easy.file("tracks.csv")), 4);  // the easy level had its cut-in too
}

// cut_in_gap: the gap the intruder cuts in at decides. On seed 2 cv survives
// 20 m and not 14, ekf_mean 7 m and not 4 (measured on seeds 1-12: cv 0 of 12
// at 20, 12 of 12 at 14; ekf_mean 2 of 12 at 10, 3 at 7 (seeds 1, 5, 9), 12 at 4).
TEST(StressEvents, CutInGapMovesTheOutcome) {
  TempDir c20, c14, k7, k4;
  const CliRun a = closed_loop(c20, "stress_cut_in_gap", 2, "cv", "--set stressors.ego_events.0.gap=20");
  const CliRun b = closed_loop(c14, "stress_cut_in_gap", 2, "cv", "--set stressors.ego_events.0.gap=14");
  const CliRun c = closed_loop(k7, "stress_cut_in_gap", 2, "ekf_mean", "--set stressors.ego_events.0.gap=7");
  const CliRun d = closed_loop(k4, "stress_cut_in_gap", 2, "ekf_mean", "--set stressors.ego_events.0.gap=4");
  for (const CliRun* r : {&a, &b, &c, &d}) ASSERT_EQ(r->exit_code, 0) << r->err;
  EXPECT_EQ(a.metrics.at("collisions").get<int>(), 0);
  EXPECT_GE(ticks_ahead_in_ego_lane(c20.file("tracks.csv")), 1);
  EXPECT_GE(b.metrics.at("collisions").get<int>(), 1);
  EXPECT_EQ(c.metrics.at("collisions").get<int>(), 0);
  EXPECT_GE(d.metrics.at("collisions").get<int>(), 1);
}

// pull_out's lane-change form (stress_pull_out_lane_change, the family's
// former scenario, kept as a control): the car stands beside the ego, pulls
// away at pull_accel (2 Hz rows: 0.5 s x 1 m/s^2 = 0.5 m/s per row while it
// accelerates in its own lane) and then enters the ego's lane ahead of it;
// the gentler the pull-away, the slower it enters. Seed 1, cv: no collision
// at 2 m/s^2, a collision at 0.5 (measured, docs/stress.md "Measured").
TEST(StressEvents, PullOutFromStandstillEntersTheEgosLaneAndItsAccelerationMovesTheOutcome) {
  TempDir one;
  const CliRun a = closed_loop(one, "stress_pull_out_lane_change", 1, "cv", "--set stressors.ego_events.0.pull_accel=1");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.metrics.at("ego_events").at("pull_out").get<int>(), 1);
  const auto rows = agent_rows(one.file("tracks.csv"), "ego_conflict_0");
  ASSERT_GE(rows.size(), 4u);
  EXPECT_LT(rows.front().speed, 0.6) << "added standing (its first row is at most 0.5 s into the pull-away)";
  int accelerating = 0;
  for (std::size_t i = 1; i < rows.size() && rows[i].lane == rows.front().lane; ++i) {
    if (std::abs(rows[i].speed - rows[i - 1].speed - 0.5) < 0.05) ++accelerating;
  }
  EXPECT_GE(accelerating, 3) << "pulls away at 1 m/s^2 in its own lane for 1.5 s or more";
  EXPECT_GE(ticks_ahead_in_ego_lane(one.file("tracks.csv")), 2);  // then in the ego's lane, ahead of it

  TempDir easy, hard;
  const CliRun e = closed_loop(easy, "stress_pull_out_lane_change", 1, "cv", "--set stressors.ego_events.0.pull_accel=2");
  const CliRun h = closed_loop(hard, "stress_pull_out_lane_change", 1, "cv", "--set stressors.ego_events.0.pull_accel=0.5");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_EQ(e.metrics.at("collisions").get<int>(), 0);
  EXPECT_GE(ticks_ahead_in_ego_lane(easy.file("tracks.csv")), 2);  // the easy level had its pull-out too
  EXPECT_GE(h.metrics.at("collisions").get<int>(), 1);
}

// pull_out across (stress_pull_out, the family): the car stands at its
// red stop line on the side street (x = 151.6, heading north) and pulls out
// across the ego's path at pull_accel from standstill. SUMO applies the
// scripted speed v = a (t - t0) exactly and integrates positions with the
// new speed (Euler, step dt = 0.1 s), so its displacement is
// a (t - t0)^2 / 2 + a dt (t - t0) / 2 to within a dt^2 / 8 (0.005 m at
// 2 m/s^2) plus the 4-decimal rounding of tracks.csv: 0.02 m and 0.02 m/s
// allow for both and still fail on any other acceleration (0.1 m/s^2 off is
// 0.05 m/s per row). Then the outcome on seed 1: cv survives 1.5 m/s^2 and
// not 2, ekf_mean, which extrapolates the pull-away, survives 2.5, every
// history-based variant collides at 6 and the oracle does not (measured on
// seeds 1-8, all alike, docs/stress.md "Measured").
TEST(StressEvents, APullOutAcrossStartsFromStandstillAtTheScriptedAccelerationAndItMovesTheOutcome) {
  constexpr double kA = 2.0, kDt = 0.1;
  TempDir d;
  const CliRun r = closed_loop(d, "stress_pull_out", 1, "cv", "--set stressors.ego_events.0.pull_accel=2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.metrics.at("ego_events").at("pull_out").get<int>(), 1);
  const auto rows = agent_rows(d.file("tracks.csv"), "ego_conflict_0");
  ASSERT_GE(rows.size(), 8u);
  std::size_t first_moving = 0;
  while (first_moving < rows.size() && rows[first_moving].speed < 1e-3) ++first_moving;
  ASSERT_GE(first_moving, 4u) << "stands at its stop line for 2 s or more before it pulls out";
  ASSERT_LT(first_moving + 4, rows.size());
  EXPECT_NEAR(rows[0].x, 151.6, 0.05);
  const double y0 = rows[0].y;
  for (std::size_t i = 1; i < first_moving; ++i) EXPECT_NEAR(rows[i].y, y0, 1e-3) << "standing, row " << i;
  const double t0 = rows[first_moving].t - rows[first_moving].speed / kA;
  int checked = 0;
  for (std::size_t i = first_moving; i < rows.size() && rows[i].lane != "r1c1-r2c1_0"; ++i) {
    const double t = rows[i].t - t0;
    EXPECT_NEAR(rows[i].speed, kA * t, 0.02) << "row " << i;
    EXPECT_NEAR(rows[i].y - y0, kA * t * t / 2 + kA * kDt * t / 2, 0.02) << "row " << i;
    EXPECT_NEAR(rows[i].x, 151.6, 0.05) << "straight across, row " << i;
    ++checked;
  }
  EXPECT_GE(checked, 5) << "2.5 s or more of its pull-out before it is past the junction";

  TempDir easy, c2, k25, k6, oracle;
  const CliRun e = closed_loop(easy, "stress_pull_out", 1, "cv", "--set stressors.ego_events.0.pull_accel=1.5");
  const CliRun c = closed_loop(c2, "stress_pull_out", 1, "cv", "--set stressors.ego_events.0.pull_accel=2");
  const CliRun k = closed_loop(k25, "stress_pull_out", 1, "ekf_mean", "--set stressors.ego_events.0.pull_accel=2.5");
  const CliRun h = closed_loop(k6, "stress_pull_out", 1, "ekf_mean", "--set stressors.ego_events.0.pull_accel=6");
  const CliRun o = closed_loop(oracle, "stress_pull_out", 1, "oracle",
                               "--set stressors.ego_events.0.pull_accel=6 --oracle-iterations 4");
  for (const CliRun* x : {&e, &c, &k, &h, &o}) ASSERT_EQ(x->exit_code, 0) << x->err;
  EXPECT_EQ(e.metrics.at("collisions").get<int>(), 0);
  EXPECT_GE(c.metrics.at("collisions").get<int>(), 1);
  EXPECT_EQ(k.metrics.at("collisions").get<int>(), 0);
  EXPECT_GE(h.metrics.at("collisions").get<int>(), 1);
  EXPECT_EQ(o.metrics.at("collisions").get<int>(), 0);
}

// red_light_runner with runner_accel: the runner pulls up to the street's
// speed at the scripted rate, beyond its type's 2.6 m/s^2 (2 Hz rows: 0.5 s x
// 6 m/s^2 = 3 m/s per row; before its own limit was raised it gained 1.3).
// On seed 1 cv still lets it pass without a collision (measured: the family
// does not separate, docs/stress.md "Measured").
TEST(StressEvents, AnAcceleratingRedLightRunnerAcceleratesAtTheScriptedRate) {
  TempDir d;
  const CliRun r = closed_loop(d, "stress_red_light_runner", 1, "cv", "--set stressors.ego_events.0.runner_accel=6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.metrics.at("ego_events").at("red_light_runner").get<int>(), 1);
  const auto rows = agent_rows(d.file("tracks.csv"), "ego_conflict_0");
  int accelerating = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (std::abs(rows[i].speed - rows[i - 1].speed - 3.0) < 0.05) ++accelerating;
  }
  EXPECT_GE(accelerating, 4) << "from about 2 m/s to the street's 20 m/s at 6 m/s^2 takes 3 s";
  EXPECT_EQ(r.metrics.at("collisions").get<int>(), 0);
}

// turn_across: the oncoming car slows at 2 m/s^2 (2 Hz rows: 1 m/s per row)
// to its 3.5 m/s turning speed, which it holds through the junction, and
// turns left through a quarter turn (heading -pi to -pi/2) across the ego's
// lane; its yaw rate builds up over the first rows of the turn, and it has
// been turning for 2 s or more before its centre is in the ego's lane (the
// turn's arc, about 12 m at 3.5 m/s, is 3.5 s long). The later it enters the
// junction, the harder: seed 1, cv survives -2.5 s and not -2, ekf_mean, which
// extrapolates the yaw rate, survives -2 (measured, docs/stress.md "Measured").
TEST(StressEvents, ATurnerAcrossTheEgosPathSlowsTurnsWithBuildingYawRateAndItsTimingMovesTheOutcome) {
  TempDir d;
  const CliRun r = closed_loop(d, "stress_turn_across", 1, "cv", "--set stressors.ego_events.0.arrival_offset=-2.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.metrics.at("ego_events").at("turn_across").get<int>(), 1);
  EXPECT_EQ(r.metrics.at("collisions").get<int>(), 0);
  const auto rows = agent_rows(d.file("tracks.csv"), "ego_conflict_0");
  ASSERT_GE(rows.size(), 8u);
  int slowing = 0;
  std::size_t first_turn = 0;  // first row on the junction
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].lane.front() == ':') {
      first_turn = i;
      break;
    }
    if (std::abs(rows[i - 1].speed - rows[i].speed - 1.0) < 0.05) ++slowing;
  }
  EXPECT_GE(slowing, 3) << "slows at 2 m/s^2 on its approach for 1.5 s or more";
  ASSERT_GT(first_turn, 0u) << "never on the junction";
  EXPECT_NEAR(std::abs(rows[first_turn - 1].heading), kPiTest, 0.01) << "comes straight towards the ego (west)";
  std::size_t in_ego_lane = 0, turned = 0;
  for (std::size_t i = first_turn; i < rows.size(); ++i) {
    if (rows[i].lane.front() == ':') {
      EXPECT_NEAR(rows[i].speed, 3.5, 0.05);
    }
    if (in_ego_lane == 0 && rows[i].y < 150.0) in_ego_lane = i;  // the ego's lane: y 146.8-150 (r1 at y = 150)
    if (turned == 0 && rows[i].lane.front() != ':') turned = i;
  }
  ASSERT_GT(in_ego_lane, 0u);
  ASSERT_GT(turned, 0u);
  EXPECT_GE(rows[in_ego_lane].t - rows[first_turn - 1].t, 2.0) << "turning for 2 s before it is in the ego's lane";
  ASSERT_LT(turned + 1, rows.size());
  EXPECT_NEAR(rows[turned + 1].heading, -kPiTest / 2, 0.1) << "a quarter turn: it leaves southwards";
  // The yaw rate builds up: the heading changes more in each of the turn's first three rows than in the one before.
  const auto dh = [&](std::size_t i) { return std::abs(rows[i].heading - rows[i - 1].heading); };
  EXPECT_GT(dh(first_turn), 0.01);
  EXPECT_GT(dh(first_turn + 2), dh(first_turn));
  EXPECT_GT(dh(first_turn + 4), dh(first_turn + 2));

  TempDir c2, k2;
  const CliRun c = closed_loop(c2, "stress_turn_across", 1, "cv", "--set stressors.ego_events.0.arrival_offset=-2");
  const CliRun k = closed_loop(k2, "stress_turn_across", 1, "ekf_mean", "--set stressors.ego_events.0.arrival_offset=-2");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  ASSERT_EQ(k.exit_code, 0) << k.err;
  EXPECT_GE(c.metrics.at("collisions").get<int>(), 1);
  EXPECT_EQ(k.metrics.at("collisions").get<int>(), 0);
}

// ramp_merge: the merger drifts from the acceleration lane's centre (y =
// -4.8) to the ego's lane centre (y = -1.6), W = 3.2 m, over T = 5 s at a
// constant lateral acceleration a = 4 W / T^2 = 0.512 m/s^2 for the first
// half and -a for the second. By hand: its lateral speed v_lat = speed x
// tan(heading) grows by a x 0.5 s = 0.256 m/s per 0.5 s row for 2.5 s and
// then falls as fast (the heading SUMO records is the one scripted, the
// speed the scripted 0.3 m/s^2 ramp); its front's lateral offset is a tau^2
// / 2, then W - a (T - tau)^2 / 2, tau s after the drift began (t0 = the
// first drift row's time minus its v_lat / a). Tolerances: 0.01 m/s and 0.02
// m, the 4-decimal rounding of tracks.csv. The front crosses the lane line
// (offset W / 2) when its rear is `gap` m ahead of an ego that kept its speed
// from before the drift: the schedule steps 0.1 s, in which the ego closes
// about 2.4 m, so the gap lies in [gap - 2.5, gap + 0.5]. Outcome (seed 1,
// measured, docs/stress.md "Measured"): at gap 4.5 cv collides and ekf_mean,
// whose turn modes extrapolate the heading's growth, does not; at 10 cv does
// not; at 0 the oracle does not.
TEST(StressEvents, AnOnRampMergerDriftsIntoTheEgosLaneWithABuildingLateralSpeedAndTheGapMovesTheOutcome) {
  constexpr double kW = 3.2, kT = 5.0, kA = 4.0 * kW / (kT * kT), kHalfLength = 2.25;
  TempDir d;
  const CliRun r = closed_loop(d, "stress_ramp_merge", 1, "cv", "--set stressors.ego_events.0.gap=10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.metrics.at("ego_events").at("ramp_merge").get<int>(), 1);
  EXPECT_EQ(r.metrics.at("collisions").get<int>(), 0);
  const auto rows = agent_rows(d.file("tracks.csv"), "ego_conflict_0");
  // The drift: rows with a heading once it drove straight along the
  // acceleration lane (its first rows there still carry the ramp's angle).
  std::vector<TrackRow> drift;
  bool straight = false;
  for (const auto& row : rows) {
    if (row.lane == "merge_0" && std::abs(row.heading) < 1e-4) straight = true;
    if (straight && (row.lane == "merge_0" || row.lane == "merge_1") && row.heading > 1e-4) drift.push_back(row);
  }
  ASSERT_GE(drift.size(), 9u) << "a 5 s drift is 9 or 10 rows 0.5 s apart";
  EXPECT_LE(drift.size(), 10u);
  const auto v_lat = [](const TrackRow& row) { return row.speed * std::tan(row.heading); };
  const double t0 = drift[0].t - v_lat(drift[0]) / kA;
  for (std::size_t i = 0; i < drift.size(); ++i) {
    const TrackRow& row = drift[i];
    const double tau = row.t - t0;
    const double expect_v = tau <= kT / 2 ? kA * tau : kA * (kT - tau);
    EXPECT_NEAR(v_lat(row), expect_v, 0.01) << "lateral speed at t = " << row.t;
    const double offset = row.y + kHalfLength * std::sin(row.heading) + 4.8;  // the front's
    const double expect_off = tau <= kT / 2 ? kA * tau * tau / 2 : kW - kA * (kT - tau) * (kT - tau) / 2;
    EXPECT_NEAR(offset, expect_off, 0.02) << "lateral offset at t = " << row.t;
    if (offset < kW / 2 - 0.1) {
      EXPECT_EQ(row.lane, "merge_0") << row.t;
    }
    if (offset > kW / 2 + 0.1) {
      EXPECT_EQ(row.lane, "merge_1") << row.t;
    }
    if (i > 0 && tau <= kT / 2) {
      EXPECT_GT(row.heading, drift[i - 1].heading) << "the heading builds up";
    }
  }
  // The crossing of the lane line, interpolated between the rows around it.
  double t_x = -1, rear_x = 0;
  for (std::size_t i = 1; i < drift.size(); ++i) {
    const double o0 = drift[i - 1].y + kHalfLength * std::sin(drift[i - 1].heading) + 4.8;
    const double o1 = drift[i].y + kHalfLength * std::sin(drift[i].heading) + 4.8;
    if (o0 < kW / 2 && o1 >= kW / 2) {
      const double f = (kW / 2 - o0) / (o1 - o0);
      t_x = drift[i - 1].t + f * (drift[i].t - drift[i - 1].t);
      const double x0 = drift[i - 1].x + kHalfLength * std::cos(drift[i - 1].heading);
      const double x1 = drift[i].x + kHalfLength * std::cos(drift[i].heading);
      rear_x = x0 + f * (x1 - x0) - 2 * kHalfLength;
    }
  }
  ASSERT_GT(t_x, 0);
  const TrackRow* before = nullptr;  // the ego's last row before the drift began
  const auto ego_rows = agent_rows(d.file("tracks.csv"), "ego");
  for (const auto& e : ego_rows) {
    if (e.t <= t0) before = &e;
  }
  ASSERT_NE(before, nullptr);
  const double gap = rear_x - (before->x + kHalfLength + before->speed * (t_x - before->t));
  EXPECT_GE(gap, 10.0 - 2.5);
  EXPECT_LE(gap, 10.0 + 0.5);

  TempDir c45, k45, o0;
  const CliRun c = closed_loop(c45, "stress_ramp_merge", 1, "cv", "--set stressors.ego_events.0.gap=4.5");
  const CliRun k = closed_loop(k45, "stress_ramp_merge", 1, "ekf_mean", "--set stressors.ego_events.0.gap=4.5");
  const CliRun o = closed_loop(o0, "stress_ramp_merge", 1, "oracle", "--set stressors.ego_events.0.gap=0 --oracle-iterations 4");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  ASSERT_EQ(k.exit_code, 0) << k.err;
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_GE(c.metrics.at("collisions").get<int>(), 1);
  EXPECT_EQ(k.metrics.at("collisions").get<int>(), 0);
  EXPECT_EQ(o.metrics.at("collisions").get<int>(), 0);
  EXPECT_GE(ticks_ahead_in_ego_lane(o0.file("tracks.csv")), 2);  // the oracle's run had its merge too
}

}  // namespace
}  // namespace trajfuse::sim
