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

}  // namespace
}  // namespace trajfuse::sim
