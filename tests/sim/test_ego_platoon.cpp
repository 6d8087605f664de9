// The ego-future study's harness pieces (docs/scenarios.md, ego.speed_profile
// and ego.sample_radius): strict reading, the scripted plan, the filter, and
// one short real run in which the ego brakes exactly as scripted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "formats/tracks_csv.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/sample.hpp"
#include "sim/ego_sample_filter.hpp"
#include "sim/ego_speed_profile.hpp"
#include "scenario/scenario.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

using namespace test;

std::string platoon_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

constexpr const char* kEgoHead = "family: highway\nego:\n  id: ego\n  depart: 1\n";

TEST(EgoPlatoonYaml, UnknownSpeedProfileKeyNamesFileLineAndPath) {
  const auto err = platoon_error([] {
    scenario_from_yaml(std::string(kEgoHead) + "  speed_profile:\n    speed: [1, 2]\n    dcel: 3\n", "s.yaml", "");
  });
  EXPECT_NE(err.find("s.yaml:7"), std::string::npos) << err;
  EXPECT_NE(err.find("unknown key 'ego.speed_profile.dcel'"), std::string::npos) << err;
}

TEST(EgoPlatoonYaml, BadValuesNameTheirKey) {
  const auto reversed = platoon_error(
      [] { scenario_from_yaml(std::string(kEgoHead) + "  speed_profile: {decel: [7, 1]}\n", "s.yaml", ""); });
  EXPECT_NE(reversed.find("s.yaml:5"), std::string::npos) << reversed;
  EXPECT_NE(reversed.find("'ego.speed_profile.decel'"), std::string::npos) << reversed;
  const auto radius =
      platoon_error([] { scenario_from_yaml(std::string(kEgoHead) + "  sample_radius: 0\n", "s.yaml", ""); });
  EXPECT_NE(radius.find("'ego.sample_radius' must be positive"), std::string::npos) << radius;
  const auto share = platoon_error(
      [] { scenario_from_yaml(std::string(kEgoHead) + "  speed_profile: {stop_share: 1.5}\n", "s.yaml", ""); });
  EXPECT_NE(share.find("'ego.speed_profile.stop_share'"), std::string::npos) << share;
}

TEST(EgoPlatoonYaml, KeysAreReadAndAbsentOnesLeaveTheResolvedScenarioAsBefore) {
  const Scenario plain = scenario_from_yaml(kEgoHead, "s.yaml", "");
  EXPECT_FALSE(plain.ego->speed_profile);
  EXPECT_FALSE(plain.ego->sample_radius);
  // The resolved ego holds exactly the four keys it had before these existed.
  const auto ego = scenario_to_json(plain)["ego"];
  EXPECT_EQ(ego.size(), 4u) << ego.dump();

  const Scenario s = scenario_from_yaml(
      std::string(kEgoHead) + "  speed_profile: {speed: 12, hold: [2, 4]}\n  sample_radius: 40\n", "s.yaml", "");
  ASSERT_TRUE(s.ego->speed_profile);
  EXPECT_EQ(s.ego->speed_profile->speed.lo, 12.0);
  EXPECT_EQ(s.ego->speed_profile->speed.hi, 12.0);
  EXPECT_EQ(s.ego->speed_profile->hold.hi, 4.0);
  EXPECT_EQ(s.ego->speed_profile->decel.hi, EgoSpeedProfile{}.decel.hi);  // default kept
  EXPECT_EQ(*s.ego->sample_radius, 40.0);
  EXPECT_EQ(scenario_to_json(s)["ego"]["sample_radius"], 40.0);
}

TEST(EgoSpeedPlan, RampsAtTheScriptedRateAndHolds) {
  // Every draw fixed except stop-or-go: from 20 m/s a phase either stops or
  // goes to 10 m/s, braking at 4 m/s^2 in both cases; 1 s in it is 16 m/s.
  EgoSpeedProfile p;
  p.speed = {10.0, 10.0};
  p.stop_share = 0.5;
  p.accel = {2.0, 2.0};
  p.decel = {4.0, 4.0};
  p.hold = {3.0, 3.0};
  EgoSpeedPlan plan(p, 7);
  plan.start(20.0);
  EXPECT_DOUBLE_EQ(plan.speed_at(0.0), 20.0);
  EXPECT_DOUBLE_EQ(plan.speed_at(1.0), 16.0);
  const auto& first = plan.phases().front();
  const double end = first.to == 0.0 ? 5.0 + 3.0 : 2.5 + 3.0;  // ramp (20 - to) / 4, then hold 3 s
  EXPECT_DOUBLE_EQ(first.end, end);
  EXPECT_DOUBLE_EQ(plan.speed_at(end - 0.1), first.to);
  // Many phases later every one starts where the last ended, at 2 or 4 m/s^2.
  plan.speed_at(500.0);
  const auto& ph = plan.phases();
  ASSERT_GT(ph.size(), 40u);
  int stops = 0;
  for (std::size_t i = 1; i < ph.size(); ++i) {
    EXPECT_EQ(ph[i].from, ph[i - 1].to);
    EXPECT_EQ(ph[i].begin, ph[i - 1].end);
    EXPECT_EQ(ph[i].rate, ph[i].to >= ph[i].from ? 2.0 : 4.0);
    stops += ph[i].to == 0.0;
  }
  EXPECT_GT(stops, 0);
  EXPECT_LT(stops, static_cast<int>(ph.size()) - 1);
}

TEST(EgoSpeedPlan, SameSeedSamePlanOtherSeedAnother) {
  const EgoSpeedProfile p;
  EgoSpeedPlan a(p, 3), b(p, 3), c(p, 4);
  for (auto* plan : {&a, &b, &c}) {
    plan->start(15.0);
    plan->speed_at(120.0);
  }
  ASSERT_EQ(a.phases().size(), b.phases().size());
  for (std::size_t i = 0; i < a.phases().size(); ++i) EXPECT_EQ(a.phases()[i].to, b.phases()[i].to);
  EXPECT_NE(a.phases()[0].to, c.phases()[0].to);
}

Track track(const std::string& agent, std::vector<std::array<double, 3>> pts) {
  Track tr;
  tr.source = "sumo";
  tr.scene = "x/1";
  tr.agent = agent;
  for (const auto& [t, x, y] : pts) {
    TrackPoint p;
    p.t_ms = static_cast<std::int64_t>(t);
    p.x = x;
    p.y = y;
    tr.points.push_back(p);
  }
  return tr;
}

Sample sample_of(const std::string& agent, double t) {
  Sample s;
  s.agent = agent;
  s.t = t;
  return s;
}

TEST(EgoSampleFilter, KeepsTargetsWithinTheRadiusOfTheEgoAtTheSampleTime) {
  TrackSet tracks;
  tracks.push_back(track("ego", {{1000, 0, 0}, {1500, 10, 0}}));
  tracks.push_back(track("ego~1", {{3000, 100, 0}}));                 // the ego after a gap
  tracks.push_back(track("near", {{1000, 30, 40}, {1500, 70, 0}, {3000, 100, 50}}));
  tracks.push_back(track("far", {{1000, 30.0, 40.1}, {2000, 0, 0}}));
  const EgoSampleFilter f(tracks, "ego", 50.0);
  EXPECT_TRUE(f.keep(sample_of("near", 1.0)));   // 3-4-5: exactly 50 m
  EXPECT_FALSE(f.keep(sample_of("far", 1.0)));   // just beyond
  EXPECT_FALSE(f.keep(sample_of("near", 1.5)));  // 60 m from the ego at 1.5 s
  EXPECT_TRUE(f.keep(sample_of("near", 3.0)));   // 50 m from "ego~1"
  EXPECT_FALSE(f.keep(sample_of("far", 2.0)));   // no ego point then
  EXPECT_FALSE(f.keep(sample_of("ego", 1.0)));   // never the ego itself
  EXPECT_FALSE(f.keep(sample_of("ego~1", 3.0)));
  EXPECT_FALSE(f.keep(sample_of("ghost", 1.0)));
}

// One short real run: an ego scripted to stop at 3 m/s^2 from whatever speed
// it enters with, a queue behind it, samples only within 30 m of it.
TEST(EgoPlatoonRun, TheEgoBrakesAsScriptedAndOnlyNearbyTargetsAreSampled) {
  TempDir dir;
  write_file(dir.file("brake.yaml"), R"(name: ego_brake_test
family: highway
duration: 25
warmup: 6
road: {length: 1200, lanes: 1, speed_limit: 20}
traffic: {demand: 2400, truck_share: 0}
stressors: {hard_braking: {rate: 0}, acceleration_bursts: {rate: 0}, cut_ins: {rate: 0}}
ego:
  id: ego
  depart: 4
  speed_profile: {stop_share: 1, decel: 3, hold: 100}
  sample_radius: 30
)");
  TempDir out;
  const auto r = simulate("--scenario " + dir.file("brake.yaml") + " --seed 2 --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const TrackSet tracks = read_tracks_csv(out.file("tracks.csv"));
  std::map<std::int64_t, const TrackPoint*> ego;
  for (const auto& tr : tracks) {
    if (tr.agent == "ego") {
      for (const auto& p : tr.points) ego[p.t_ms] = &p;
    }
  }
  ASSERT_GT(ego.size(), 20u);
  const double v0 = *ego.begin()->second->speed;
  ASSERT_GT(v0, 3.0) << "the ego must still be braking when recording starts";
  // Braking at 3 m/s^2: 1.5 m/s less every 0.5 s tick until it stands.
  int braking_ticks = 0;
  for (auto it = std::next(ego.begin()); it != ego.end(); ++it) {
    const double before = *std::prev(it)->second->speed, now = *it->second->speed;
    EXPECT_NEAR(now, std::max(0.0, before - 1.5), 0.02) << "t = " << it->first;
    braking_ticks += before > 1.5;
  }
  EXPECT_GE(braking_ticks, 1);
  EXPECT_LT(*ego.rbegin()->second->speed, 1e-6);

  // Every sample's target is within 30 m of the ego at its time; none is the ego.
  std::map<std::pair<std::string, std::int64_t>, const TrackPoint*> at;
  for (const auto& tr : tracks) {
    for (const auto& p : tr.points) at[{tr.agent, p.t_ms}] = &p;
  }
  const auto samples = read_samples(out.file("samples.jsonl"));
  ASSERT_GT(samples.size(), 10u);
  for (const auto& s : samples) {
    EXPECT_NE(s.agent, "ego");
    const auto t = static_cast<std::int64_t>(std::llround(s.t * 1000.0));
    const TrackPoint* p = at.at({s.agent, t});
    const TrackPoint* e = ego.at(t);
    EXPECT_LE(std::hypot(p->x - e->x, p->y - e->y), 30.0) << s.id;
    EXPECT_TRUE(s.ego_future.has_value()) << s.id;
  }
  const auto m = manifest(out);
  EXPECT_EQ(m["counts"]["samples"].get<std::size_t>(), samples.size());
  EXPECT_GE(m["events"]["stressors"]["ego_speed_phases"].get<int>(), 1);
}

}  // namespace
}  // namespace trajfuse::sim
