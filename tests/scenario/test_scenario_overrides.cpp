// `--set key.path=value`: a YAML patch before the strict scenario reader.
#include <gtest/gtest.h>

#include "predictor/errors.hpp"
#include "scenario/scenario_overrides.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse::sim {
namespace {

using trajfuse::test::run_cli;
using trajfuse::test::source_dir;

std::string highway() { return source_dir() + "/scenarios/highway.yaml"; }

TEST(ScenarioOverrides, ParsesKeyPathAndValue) {
  const auto o = parse_override("stressors.hard_braking.decel=[5, 6]");
  EXPECT_EQ(o.key, "stressors.hard_braking.decel");
  EXPECT_EQ(o.value, "[5, 6]");
  EXPECT_THROW(parse_override("traffic.demand"), InputError);
  EXPECT_THROW(parse_override("traffic..demand=3"), InputError);
  EXPECT_THROW(parse_override("=3"), InputError);
}

TEST(ScenarioOverrides, OverridesReplaceTheFileValuesAndLeaveTheRest) {
  const Scenario base = load_scenario(highway());
  const Scenario s = load_scenario_with_overrides(
      highway(), {parse_override("traffic.demand=1234"), parse_override("stressors.hard_braking.decel=[5, 6]"),
                  parse_override("duration=42"), parse_override("traffic.demand=999")});
  EXPECT_EQ(s.traffic.demand, 999.0);  // the later override wins
  EXPECT_EQ(s.duration, 42.0);
  EXPECT_EQ(s.stressors.hard_braking.decel.lo, 5.0);
  EXPECT_EQ(s.stressors.hard_braking.decel.hi, 6.0);
  EXPECT_EQ(s.traffic.truck_share, base.traffic.truck_share);
  EXPECT_EQ(std::get<HighwayRoad>(s.road).lanes, std::get<HighwayRoad>(base.road).lanes);
}

TEST(ScenarioOverrides, MistypedKeyIsAnErrorNamingIt) {
  try {
    load_scenario_with_overrides(highway(), {parse_override("road.lenght=10")});
    FAIL() << "accepted an unknown key";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'road.lenght'"), std::string::npos) << e.what();
  }
}

TEST(ScenarioOverrides, PathThroughAScalarIsAnError) {
  try {
    load_scenario_with_overrides(highway(), {parse_override("duration.x=1")});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'duration' is not a mapping"), std::string::npos) << e.what();
  }
}

TEST(ScenarioOverrides, BadValueIsCheckedLikeOneInTheFile) {
  EXPECT_THROW(load_scenario_with_overrides(highway(), {parse_override("traffic.demand=lots")}), InputError);
}

TEST(SimulateSetOption, UnknownKeyExitsTwoNamingTheKey) {
  const auto r = run_cli("simulate --scenario " + highway() + " --seed 1 --set traffic.demnd=5 --out /tmp/unused-set");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("traffic.demnd"), std::string::npos) << r.err;
}

std::string red_light() { return source_dir() + "/scenarios/conflict_urban_red_light.yaml"; }
std::string brake() { return source_dir() + "/scenarios/conflict_highway_brake.yaml"; }

// The difficulty keys of the conflict scenarios sit in list entries
// (stressors.ego_events); a numeric path part indexes them (issue 20).
TEST(ScenarioOverrides, NumericPartIndexesAListEntry) {
  const Scenario s = load_scenario_with_overrides(
      brake(), {parse_override("stressors.ego_events.0.brake_decel=4.5"), parse_override("stressors.ego_events.0.gap=7")});
  ASSERT_EQ(s.stressors.ego_events.size(), 1u);
  EXPECT_EQ(s.stressors.ego_events[0].brake_decel, 4.5);
  EXPECT_EQ(s.stressors.ego_events[0].gap, 7.0);
  EXPECT_EQ(s.stressors.ego_events[0].behind, 15.0);  // the file's value, untouched
}

TEST(ScenarioOverrides, IndexPastTheListIsAnErrorNamingTheKey) {
  try {
    load_scenario_with_overrides(brake(), {parse_override("stressors.ego_events.1.gap=7")});
    FAIL() << "accepted an index past the list";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stressors.ego_events.1.gap"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_scenario_with_overrides(brake(), {parse_override("stressors.ego_events.first.gap=7")}), InputError);
}

// The red-light runner's difficulty keys, range-checked like any other value.
TEST(ScenarioOverrides, RunnerSpeedAndArrivalOffsetAreCheckedKeys) {
  const Scenario s = load_scenario_with_overrides(red_light(), {parse_override("stressors.ego_events.0.runner_speed=10"),
                                                                parse_override("stressors.ego_events.0.arrival_offset=-1.5")});
  EXPECT_EQ(s.stressors.ego_events[0].runner_speed, 10.0);
  EXPECT_EQ(s.stressors.ego_events[0].arrival_offset, -1.5);
  EXPECT_THROW(load_scenario_with_overrides(red_light(), {parse_override("stressors.ego_events.0.runner_speed=45")}),
               InputError);
  EXPECT_THROW(load_scenario_with_overrides(red_light(), {parse_override("stressors.ego_events.0.arrival_offset=11")}),
               InputError);
}

// The keys of the runner's acceleration and of the pull-out (issue 20), checked the same way.
TEST(ScenarioOverrides, RunnerAccelAndPullOutKeysAreChecked) {
  const Scenario s = load_scenario_with_overrides(red_light(), {parse_override("stressors.ego_events.0.runner_accel=4.5")});
  EXPECT_EQ(s.stressors.ego_events[0].runner_accel, 4.5);
  EXPECT_THROW(load_scenario_with_overrides(red_light(), {parse_override("stressors.ego_events.0.runner_accel=-1")}),
               InputError);
  const std::string pull = source_dir() + "/scenarios/stress_pull_out.yaml";
  const Scenario p = load_scenario_with_overrides(pull, {parse_override("stressors.ego_events.0.pull_accel=1.5")});
  EXPECT_EQ(p.stressors.ego_events[0].kind, "pull_out");
  EXPECT_EQ(p.stressors.ego_events[0].pull_accel, 1.5);
  EXPECT_EQ(p.stressors.ego_events[0].ahead, 40.0);
  EXPECT_THROW(load_scenario_with_overrides(pull, {parse_override("stressors.ego_events.0.pull_accel=0")}), InputError);
  EXPECT_THROW(load_scenario_with_overrides(pull, {parse_override("stressors.ego_events.0.ahead=-5")}), InputError);
  EXPECT_THROW(load_scenario_with_overrides(pull, {parse_override("stressors.ego_events.0.kind=pull_in")}), InputError);
}

// The keys of the turner and of the on-ramp merger (issue 20, stress families
// turn_across and ramp_merge), checked the same way.
TEST(ScenarioOverrides, TurnAcrossAndRampMergeKeysAreChecked) {
  const std::string turn = source_dir() + "/scenarios/stress_turn_across.yaml";
  const Scenario t = load_scenario_with_overrides(turn, {parse_override("stressors.ego_events.0.arrival_offset=-2.5")});
  EXPECT_EQ(t.stressors.ego_events[0].kind, "turn_across");
  EXPECT_EQ(t.stressors.ego_events[0].arrival_offset, -2.5);
  EXPECT_EQ(t.stressors.ego_events[0].turn_speed, 3.5);
  EXPECT_THROW(load_scenario_with_overrides(turn, {parse_override("stressors.ego_events.0.turn_speed=0")}), InputError);
  EXPECT_THROW(load_scenario_with_overrides(turn, {parse_override("stressors.ego_events.0.route=[r1c2-r1c1]")}),
               InputError);
  const std::string merge = source_dir() + "/scenarios/stress_ramp_merge.yaml";
  const Scenario m = load_scenario_with_overrides(merge, {parse_override("stressors.ego_events.0.gap=4.5")});
  EXPECT_EQ(m.stressors.ego_events[0].kind, "ramp_merge");
  EXPECT_EQ(m.stressors.ego_events[0].gap, 4.5);  // the family's difficulty key
  EXPECT_EQ(m.stressors.ego_events[0].merge_accel, 0.3);
  EXPECT_EQ(m.stressors.ego_events[0].merge_speed, 6.0);
  EXPECT_EQ(m.stressors.ego_events[0].lane_change_duration, 5.0);  // the drift's duration
  EXPECT_THROW(load_scenario_with_overrides(merge, {parse_override("stressors.ego_events.0.gap=-1")}), InputError);
  EXPECT_THROW(load_scenario_with_overrides(merge, {parse_override("stressors.ego_events.0.merge_accel=0")}), InputError);
  EXPECT_THROW(load_scenario_with_overrides(merge, {parse_override("stressors.ego_events.0.merge_speed=31")}),
               InputError);
}

TEST(ClosedLoopSetOption, UnknownKeyExitsTwoNamingTheKey) {
  const auto r = run_cli("closed-loop --scenario " + brake() +
                         " --seeds 1 --predictor cv --set stressors.ego_events.0.brake_decl=5 --out /tmp/unused-cl-set");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("brake_decl"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace trajfuse::sim
