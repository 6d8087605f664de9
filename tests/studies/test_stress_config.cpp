// configs/stress.yaml reading (studies/stress_config.hpp): everything that
// would fail a run is exit 2 before anything runs, naming the file and key.
#include <gtest/gtest.h>

#include "predictor/errors.hpp"
#include "studies/stress_config.hpp"
#include "tests/studies/test_sweep_support.hpp"

namespace trajfuse::sim {
namespace {

using test::TempDir;

std::string family(const std::string& levels, const std::string& extra = "") {
  return "families:\n  brake:\n    scenario: " + test::scenario_file("conflict_highway_brake") +
         "\n    parameter: stressors.ego_events.0.brake_decel\n    range: [0, 9]\n    levels: " + levels + "\n" + extra;
}

StressConfig parse(const std::string& body) { return stress_config_from_yaml(body, "s.yaml", "/"); }

std::string error_of(const std::string& body) {
  try {
    parse(body);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kHead = "name: t\nseeds: \"1..3\"\nvariants: [cv, oracle]\n";

TEST(StressConfig, ReadsFamiliesLevelsAndTheSweepOfTheirRuns) {
  const StressConfig c = parse(kHead + family("[2, 5, 9]", "    quick_levels: [2, 9]\n") + "quick: {seeds: [7]}\n");
  ASSERT_EQ(c.families.size(), 1u);
  EXPECT_EQ(c.families[0].level_values, (std::vector<double>{2, 5, 9}));
  const SweepConfig s = stress_sweep(c, "", "", "id");
  const auto jobs = expand_grid(s);
  EXPECT_EQ(jobs.size(), 3u * 3u * 2u);  // levels x seeds x variants
  EXPECT_EQ(jobs.front().id, "brake/stressors.ego_events.0.brake_decel=2/seed-1/cv");
  const StressConfig q = quick_view(c);
  EXPECT_EQ(q.families[0].levels, (std::vector<std::string>{"2", "9"}));
  EXPECT_EQ(q.seeds, (std::vector<std::int64_t>{7}));
}

TEST(StressConfigErrors, LevelOutsideTheFamilysRangeNamesTheKeyAndLine) {
  const std::string e = error_of(kHead + family("[2, 5, 12]"));
  EXPECT_NE(e.find("s.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("families.brake.levels"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the family's range"), std::string::npos) << e;
}

// The scenario's strict reader sees each level: a key path that does not exist is exit 2 now.
TEST(StressConfigErrors, ParameterTheScenarioDoesNotHaveIsRefused) {
  std::string body = kHead + family("[2, 5]");
  body.replace(body.find("brake_decel"), 11, "brake_decl");
  const std::string e = error_of(body);
  EXPECT_NE(e.find("families.brake.parameter"), std::string::npos) << e;
  EXPECT_NE(e.find("brake_decl"), std::string::npos) << e;
}

TEST(StressConfigErrors, UnknownFamilyOrLevelInQuickIsRefused) {
  EXPECT_NE(error_of(kHead + family("[2, 5]") + "quick: {seeds: [7], families: [brakes]}\n").find("'brakes' does not exist"),
            std::string::npos);
  EXPECT_NE(error_of(kHead + family("[2, 5]", "    quick_levels: [3]\n")).find("families.brake.quick_levels"),
            std::string::npos);
}

TEST(StressConfigErrors, MissingCheckpointNamesTheKeyAndFile) {
  const std::string head = "name: t\nseeds: [1]\nvariants: [cv, fused]\n";
  const std::string e = error_of(head + "checkpoints: {baseline: /nowhere/b.json, fusion: /nowhere/f.json}\n" + family("[2, 5]"));
  EXPECT_NE(e.find("checkpoints.baseline"), std::string::npos) << e;
  EXPECT_NE(e.find("/nowhere/b.json"), std::string::npos) << e;
  // Neither checkpoints nor training for fused: refused, naming the key.
  EXPECT_NE(error_of(head + family("[2, 5]")).find("checkpoints.baseline"), std::string::npos);
}

TEST(StressConfigErrors, TrainingSeedsMustBeDisjointFromTheStressSeeds) {
  const std::string e = error_of(kHead + "training: {seeds: [3], heldout_seeds: [9]}\n" + family("[2, 5]"));
  EXPECT_NE(e.find("seeds"), std::string::npos) << e;
  EXPECT_NE(e.find("disjoint"), std::string::npos) << e;
}

TEST(StressConfigErrors, LevelsMustRunOneWayAndVariantsMustExist) {
  EXPECT_NE(error_of(kHead + family("[2, 5, 3]")).find("strictly"), std::string::npos);
  EXPECT_NE(error_of("name: t\nseeds: [1]\nvariants: [cv, psychic]\n" + family("[2, 5]")).find("psychic"),
            std::string::npos);
}

TEST(StressCli, BadConfigExitsTwoBeforeAnythingRuns) {
  TempDir dir;
  const std::string cfg = dir.file("s.yaml");
  test::write_file(cfg, kHead + family("[2, 5, 12]"));
  const auto r = test::run_cli("stress --config " + cfg + " --out " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("families.brake.levels"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out")));
}

TEST(StressConfigErrors, HostileFamilyEntriesNameFileLineAndKey) {
  // kHead is lines 1-3, family() lines 4-9, its extra line 10.
  EXPECT_EQ(error_of(kHead + family("[2, 5]", "    levelz: 1\n")), "s.yaml:10: unknown key 'families.brake.levelz'");
  EXPECT_EQ(error_of(kHead + "families:\n  b/x: {}\n"), "s.yaml:5: family name 'b/x' may hold letters, digits, '_', '-', '.'");
  EXPECT_EQ(error_of(kHead + "families: {}\n"), "s.yaml:4: key 'families' must map family names to their definitions");
  EXPECT_EQ(error_of(kHead), "s.yaml:1: key 'families' is required (name: {scenario, parameter, range, levels})");
  EXPECT_EQ(error_of(kHead + family("[2, 5]") + "bootstrap:\n  confidence: 1\n"),
            "s.yaml:11: key 'bootstrap.confidence' must be in (0, 1)");
}

}  // namespace
}  // namespace trajfuse::sim
