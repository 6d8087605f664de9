// configs/sim.yaml and scenarios/*.yaml against the defaults in code.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/predictor_config.hpp"
#include "scenario/scenario.hpp"
#include "scenario/sim_config.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse::sim {
namespace {

std::string repo(const std::string& rel) { return test::source_dir() + "/" + rel; }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SimConfig, FileStatesExactlyTheDefaults) {
  const SimConfig file = load_sim_config(repo("configs/sim.yaml"));
  EXPECT_EQ(dump_json(sim_config_to_json(file)), dump_json(sim_config_to_json(SimConfig{})));
}

TEST(SimConfig, SampleGeometryIsThePredictors) {
  // Samples feed the predictor: dt, H and T must be those of configs/predictor.yaml.
  const SimConfig sim = load_sim_config(repo("configs/sim.yaml"));
  const PredictorConfig pred = load_predictor_config(repo("configs/predictor.yaml"));
  EXPECT_EQ(sim.windows.dt, pred.dt);
  EXPECT_EQ(sim.windows.history, pred.history);
  EXPECT_EQ(sim.windows.horizon, pred.horizon);
  EXPECT_EQ(sim.windows.regime.min_heading_step, pred.min_heading_step);
}

TEST(SimConfig, UnknownKeyIsAnErrorNamingItsPath) {
  const auto err = error_of([] { sim_config_from_yaml("windows:\n  neighbors:\n    radios: 30\n", "c.yaml"); });
  EXPECT_NE(err.find("c.yaml:3"), std::string::npos) << err;
  EXPECT_NE(err.find("windows.neighbors.radios"), std::string::npos) << err;
}

TEST(SimConfig, RecordingPeriodMustBeWholeSteps) {
  const auto err = error_of([] { sim_config_from_yaml("sumo: {step_length: 0.3}\n", "c.yaml"); });
  EXPECT_NE(err.find("recording.period"), std::string::npos) << err;
  const auto err2 = error_of([] { sim_config_from_yaml("windows: {stride: 0.25}\n", "c.yaml"); });
  EXPECT_NE(err2.find("windows.stride"), std::string::npos) << err2;
}

TEST(ScenarioFiles, EachFamilyFileStatesExactlyItsDefaults) {
  for (Family f : kBuiltinFamilies) {
    const std::string name = family_name(f);
    const Scenario file = load_scenario(repo("scenarios/" + name + ".yaml"));
    EXPECT_EQ(file.family, f);
    EXPECT_EQ(dump_json(scenario_to_json(file)), dump_json(scenario_to_json(default_scenario(f)))) << name;
  }
}

TEST(ScenarioFiles, EveryScenarioFileLoads) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(repo("scenarios"))) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_scenario(entry.path().string())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 6);
}

TEST(ScenarioFiles, NoisyVariantDiffersOnlyInNameAndPerception) {
  Scenario noisy = load_scenario(repo("scenarios/highway_noisy.yaml"));
  EXPECT_DOUBLE_EQ(noisy.perception.position_sigma, 0.2);
  EXPECT_EQ(default_scenario(Family::kHighway).perception.position_sigma, 0.0);
  noisy.name = "highway";
  noisy.description = default_scenario(Family::kHighway).description;
  noisy.perception = {};
  EXPECT_EQ(dump_json(scenario_to_json(noisy)), dump_json(scenario_to_json(default_scenario(Family::kHighway))));
}

TEST(ScenarioYaml, UnknownKeyIsAnErrorNamingItsPathAndLine) {
  const auto err = error_of([] {
    scenario_from_yaml("family: highway\nstressors:\n  hard_braking:\n    rat: 3\n", "s.yaml", "");
  });
  EXPECT_NE(err.find("s.yaml:4"), std::string::npos) << err;
  EXPECT_NE(err.find("unknown key 'stressors.hard_braking.rat'"), std::string::npos) << err;
}

TEST(ScenarioYaml, HostileEgoEventsNameFileLineAndTheEventsKeyPath) {
  const std::string head = "family: highway\nstressors:\n  ego_events:\n    - kind: cut_in\n";
  EXPECT_EQ(error_of([&] { scenario_from_yaml(head + "    - kind: cut_in\n      brake_decl: 3\n", "s.yaml", ""); }),
            "s.yaml:6: unknown key 'stressors.ego_events[1].brake_decl'");
  EXPECT_EQ(error_of([&] { scenario_from_yaml(head + "    - at: soon\n", "s.yaml", ""); }),
            "s.yaml:5: key 'stressors.ego_events[1].at' must be a number");
  EXPECT_EQ(error_of([] { scenario_from_yaml("family: highway\nstressors:\n  ego_events: {a: 1}\n", "s.yaml", ""); }),
            "s.yaml:3: key 'stressors.ego_events' must be a list of events");
  EXPECT_EQ(error_of([] { scenario_from_yaml("family: highway\n\nroad:\n  rows: 3\n", "s.yaml", ""); }),
            "s.yaml:4: unknown key 'road.rows'");
}

TEST(ScenarioYaml, FamilyOnlyKeysAreRejectedElsewhere) {
  EXPECT_NE(error_of([] { scenario_from_yaml("family: highway\nroad: {rows: 3}\n", "s.yaml", ""); })
                .find("unknown key 'road.rows'"),
            std::string::npos);
  EXPECT_NE(error_of([] { scenario_from_yaml("family: sumo\nsumo: {net: x}\nroad: {}\n", "s.yaml", ""); })
                .find("'road' does not apply"),
            std::string::npos);
  EXPECT_NE(error_of([] { scenario_from_yaml("family: motorway\n", "s.yaml", ""); }).find("unknown family"),
            std::string::npos);
}

TEST(ScenarioYaml, OverridesOnlyWhatItSays) {
  const Scenario s = scenario_from_yaml(
      "family: curves\nname: tight\nroad: {radii: [30, 40]}\nstressors: {hard_braking: {decel: 6}}\n", "s.yaml", "");
  EXPECT_EQ(s.name, "tight");
  const auto& road = std::get<CurvesRoad>(s.road);
  EXPECT_EQ(road.radii, (std::vector<double>{30.0, 40.0}));
  EXPECT_EQ(road.straight_length, CurvesRoad{}.straight_length);
  EXPECT_DOUBLE_EQ(s.stressors.hard_braking.decel.lo, 6.0);  // one number: a fixed value
  EXPECT_DOUBLE_EQ(s.stressors.hard_braking.decel.hi, 6.0);
  EXPECT_EQ(s.traffic.demand, default_scenario(Family::kCurves).traffic.demand);
}

TEST(ScenarioYaml, OutOfRangeValuesAreErrorsNamingTheKey) {
  EXPECT_NE(error_of([] {
              scenario_from_yaml("family: highway\nstressors: {hard_braking: {decel: [4, 9]}}\n", "s.yaml", "");
            }).find("stressors.hard_braking.decel"),
            std::string::npos);
  EXPECT_NE(error_of([] { scenario_from_yaml("family: highway\nroad: {lanes: 0}\n", "s.yaml", ""); })
                .find("road.lanes"),
            std::string::npos);
  EXPECT_NE(error_of([] { scenario_from_yaml("family: highway\nname: a/b\n", "s.yaml", ""); }).find("'name'"),
            std::string::npos);
  EXPECT_NE(error_of([] { scenario_from_yaml("family: highway\ncollisions: {action: explode}\n", "s.yaml", ""); })
                .find("collisions.action"),
            std::string::npos);
  EXPECT_NE(error_of([] { scenario_from_yaml("family: highway\nperception: {latency: 0.0004}\n", "s.yaml", ""); })
                .find("perception.latency"),
            std::string::npos);
}

TEST(ScenarioYaml, MissingSumoFileIsNamed) {
  test::TempDir dir;
  const auto err = error_of([&] {
    scenario_from_yaml("family: sumo\nsumo:\n  net: nowhere.net.xml\n", "s.yaml", dir.path().string());
  });
  EXPECT_NE(err.find("s.yaml:3"), std::string::npos) << err;
  EXPECT_NE(err.find("sumo.net"), std::string::npos) << err;
  EXPECT_NE(err.find("nowhere.net.xml"), std::string::npos) << err;
}

TEST(ScenarioYaml, SumoPathsAreRelativeToTheScenarioFile) {
  test::TempDir dir;
  std::filesystem::create_directory(dir.path() / "inputs");
  test::write_file(dir.file("inputs/x.net.xml"), "<net/>");
  const Scenario s =
      scenario_from_yaml("family: sumo\nsumo: {net: inputs/x.net.xml}\nego: {id: v1}\n", "s.yaml", dir.path().string());
  EXPECT_EQ(resolve_path(s.base_dir, std::get<ExternalScenario>(s.road).net), dir.file("inputs/x.net.xml"));
  ASSERT_TRUE(s.ego.has_value());
  EXPECT_EQ(s.ego->id, "v1");
  EXPECT_FALSE(s.ego->depart.has_value());
}

}  // namespace
}  // namespace trajfuse::sim
