// Sweep definitions, grid expansion (include/exclude) and shards: no SUMO run.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "predictor/errors.hpp"
#include "studies/sweep_grid.hpp"
#include "studies/sweep_shard.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse::sim {
namespace {

using trajfuse::test::source_dir;

std::string scenarios_dir() { return source_dir() + "/scenarios"; }

SweepConfig parse_sweep(const std::string& body) {
  return sweep_config_from_yaml("name: t\nscenarios: {highway: highway.yaml, curves: curves.yaml}\n" + body, "t.yaml",
                                scenarios_dir());
}

std::vector<std::string> ids(const std::vector<SweepJob>& jobs) {
  std::vector<std::string> out;
  for (const auto& j : jobs) out.push_back(j.id);
  return out;
}

TEST(SweepGrid, FullGridIsTheProductOfItsAxes) {
  const auto c = parse_sweep("parameters: {traffic.demand: [1000, 2000, 3000], duration: [10, 20]}\nseeds: [1, 2]\n");
  EXPECT_EQ(expand_grid(c).size(), 2u * 3u * 2u * 2u);
}

TEST(SweepGrid, IdsNameScenarioSortedParametersAndSeed) {
  const auto c = sweep_config_from_yaml(
      "name: t\nscenarios: {highway: highway.yaml}\n"
      "parameters: {traffic.demand: [3000], duration: [60]}\nseeds: [3]\n",
      "t.yaml", scenarios_dir());
  const auto jobs = expand_grid(c);
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].id, "highway/duration=60/traffic.demand=3000/seed-3");
  EXPECT_EQ(jobs[0].seed, 3);
  EXPECT_EQ(jobs[0].scenario_file, scenarios_dir() + "/highway.yaml");
}

TEST(SweepGrid, ClosedLoopIdsEndWithTheVariant) {
  const auto c = sweep_config_from_yaml(
      "name: t\ncommand: closed-loop\nscenarios: {highway: highway.yaml}\nseeds: [3]\nvariants: [fused, cv]\n",
      "t.yaml", scenarios_dir());
  const std::vector<std::string> expected = {"highway/seed-3/cv", "highway/seed-3/fused"};
  EXPECT_EQ(ids(expand_grid(c)), expected);
}

// closed-loop takes --set since issue 20, so its sweeps may have parameters;
// the variant's own arguments (checkpoints) go to its jobs only.
TEST(SweepGrid, ClosedLoopJobsCarryTheirParametersAndTheirVariantsArguments) {
  auto c = sweep_config_from_yaml("name: t\ncommand: closed-loop\nscenarios: {highway: highway.yaml}\n"
                                  "parameters: {traffic.demand: [700]}\nseeds: [3]\nvariants: [baseline, cv]\n",
                                  "t.yaml", scenarios_dir());
  c.variant_args = {{"baseline", {"--baseline-checkpoint", "b.json"}}};
  const auto jobs = expand_grid(c);
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].id, "highway/traffic.demand=700/seed-3/baseline");
  const std::vector<std::string> baseline = {"closed-loop", "--scenario", scenarios_dir() + "/highway.yaml", "--seeds",
                                             "3..3", "--predictor", "baseline", "--set", "traffic.demand=700",
                                             "--baseline-checkpoint", "b.json", "--out", "d"};
  EXPECT_EQ(job_arguments(c, jobs[0], "d"), baseline);
  const std::vector<std::string> cv = {"closed-loop", "--scenario", scenarios_dir() + "/highway.yaml", "--seeds",
                                       "3..3", "--predictor", "cv", "--set", "traffic.demand=700", "--out", "d"};
  EXPECT_EQ(job_arguments(c, jobs[1], "d"), cv);
}

TEST(SweepGrid, ExcludeDropsEveryJobMatchingAllKeysOfAnEntry) {
  const auto c = parse_sweep(
      "parameters: {traffic.demand: [1000, 2000]}\nseeds: [1, 2]\n"
      "exclude: [{scenario: curves, traffic.demand: 2000}, {seed: 2, scenario: highway}]\n");
  // 8 jobs; the first entry removes curves x 2000 x {1,2}, the second highway x seed 2 x {1000,2000}.
  const std::vector<std::string> expected = {"curves/traffic.demand=1000/seed-1", "curves/traffic.demand=1000/seed-2",
                                             "highway/traffic.demand=1000/seed-1", "highway/traffic.demand=2000/seed-1"};
  EXPECT_EQ(ids(expand_grid(c)), expected);
}

TEST(SweepGrid, IncludeAddsJobsAfterExcludeAndDeduplicatesGridJobs) {
  const auto c = parse_sweep(
      "parameters: {traffic.demand: [1000]}\nseeds: [1]\n"
      "exclude: [{scenario: curves}]\n"
      "include: [{scenario: curves, seed: 9, traffic.demand: 1000}, {scenario: highway, seed: 1, traffic.demand: 1000},"
      " {scenario: highway, seed: 5}]\n");
  const std::vector<std::string> expected = {"curves/traffic.demand=1000/seed-9", "highway/seed-5",
                                             "highway/traffic.demand=1000/seed-1"};
  EXPECT_EQ(ids(expand_grid(c)), expected);
}

TEST(SweepGrid, SeedRangeExpandsInclusive) {
  const auto c = parse_sweep("seeds: \"3..6\"\n");
  EXPECT_EQ(c.seeds, (std::vector<std::int64_t>{3, 4, 5, 6}));
}

TEST(SweepGrid, JobArgumentsCarryOverridesExtraArgsAndOut) {
  const auto c = parse_sweep("parameters: {traffic.demand: [1000]}\nseeds: [4]\nargs: [--duration, \"10\"]\n");
  const auto jobs = expand_grid(c);
  ASSERT_EQ(jobs.size(), 2u);
  const std::vector<std::string> expected = {"simulate", "--scenario", scenarios_dir() + "/curves.yaml", "--seed", "4",
                                             "--set", "traffic.demand=1000", "--duration", "10", "--out", "/o/x"};
  EXPECT_EQ(job_arguments(c, jobs[0], "/o/x"), expected);
}

TEST(SweepGrid, ClosedLoopJobsNameTheirSeedRangeAndPredictor) {
  const auto c = sweep_config_from_yaml(
      "name: t\ncommand: closed-loop\nscenarios: {highway: highway.yaml}\nseeds: [2]\nvariants: [cv, fused]\n", "t.yaml",
      scenarios_dir());
  const auto jobs = expand_grid(c);
  ASSERT_EQ(jobs.size(), 2u);
  const std::vector<std::string> expected = {"closed-loop", "--scenario", scenarios_dir() + "/highway.yaml", "--seeds",
                                             "2..2", "--predictor", "cv", "--out", "d"};
  EXPECT_EQ(job_arguments(c, jobs[0], "d"), expected);
}

void expect_input_error(const std::string& body, const std::string& fragment) {
  try {
    parse_sweep(body);
    ADD_FAILURE() << "accepted: " << body;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(SweepConfigErrors, UnknownKeyNamesFileLineAndKeyPath) {
  expect_input_error("seeds: [1]\njob: {timeout: 5, retrys: 2}\n", "t.yaml:4: unknown key 'job.retrys'");
}

TEST(SweepConfigErrors, ExcludeOfAnAxisTheGridLacksIsAnError) {
  expect_input_error("seeds: [1]\nexclude: [{traffic.demand: 3}]\n", "not an axis");
}

TEST(SweepConfigErrors, IncludeNeedsAKnownScenarioAndASeed) {
  expect_input_error("seeds: [1]\ninclude: [{scenario: nowhere, seed: 1}]\n", "unknown scenario 'nowhere'");
  expect_input_error("seeds: [1]\ninclude: [{scenario: highway}]\n", "needs scenario and seed");
}

TEST(SweepConfigErrors, MissingScenarioFileIsNamed) {
  try {
    sweep_config_from_yaml("name: t\nscenarios: {x: nope.yaml}\nseeds: [1]\n", "t.yaml", scenarios_dir());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.yaml"), std::string::npos) << e.what();
  }
}

TEST(SweepConfigErrors, VariantsBelongToClosedLoopOnly) {
  expect_input_error("seeds: [1]\nvariants: [cv]\n", "closed-loop only");
}

TEST(SweepConfigErrors, RepeatedSeedIsAnError) { expect_input_error("seeds: [1, 1]\n", "twice"); }

TEST(SweepShippedConfigs, SmokeExpandsToSevenJobs) {
  // 2 demands x 2 seeds on highway (4), curves at 1500 only (2), one include (1).
  const auto c = load_sweep_config(source_dir() + "/configs/sweeps/smoke.yaml");
  EXPECT_EQ(expand_grid(c).size(), 7u);
  EXPECT_EQ(c.slurm.shards, 3);
}

TEST(SweepShippedConfigs, FamiliesParsesAndCoversEveryBuiltinFamily) {
  const auto c = load_sweep_config(source_dir() + "/configs/sweeps/families.yaml");
  std::set<std::string> scenarios;
  for (const auto& j : expand_grid(c)) scenarios.insert(j.scenario);
  EXPECT_EQ(scenarios, (std::set<std::string>{"curves", "highway", "onramp_merge", "roundabout", "stop_and_go",
                                              "urban_grid"}));
}

TEST(SweepDefaults, PolicyAndSlurmDefaultsAreTheDocumentedOnes) {
  const auto c = parse_sweep("seeds: [1]\n");
  EXPECT_EQ(c.job.timeout, 1800.0);
  EXPECT_EQ(c.job.retries, 1);
  EXPECT_EQ(c.slurm.shards, 4);
  EXPECT_EQ(c.slurm.cpus_per_task, 2);
  EXPECT_EQ(c.command, "simulate");
  ASSERT_TRUE(c.summary.empty());
}

// ---- shards ----------------------------------------------------------------

TEST(SweepShard, Fnv1aMatchesPublishedTestVectors) {
  // From the FNV reference test suite (Fowler, Noll, Vo): "" and "a", "foobar".
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(SweepShard, ParsesIndexOverCountAndRejectsOutOfRange) {
  const Shard s = parse_shard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  for (const char* bad : {"5/5", "-1/3", "1/0", "1", "a/b", "1/3x", "/3"}) {
    EXPECT_THROW(parse_shard(bad), InputError) << bad;
  }
}

std::vector<SweepJob> big_grid() {
  return expand_grid(parse_sweep("parameters: {traffic.demand: [1000, 2000, 3000], duration: [10, 20, 30]}\nseeds: \"1..6\"\n"));
}

TEST(SweepShard, ShardsPartitionTheSweep) {
  const auto jobs = big_grid();  // 2 x 3 x 3 x 6 = 108 jobs
  ASSERT_EQ(jobs.size(), 108u);
  for (int n : {1, 2, 3, 7}) {
    std::multiset<std::string> seen;
    for (int i = 0; i < n; ++i) {
      for (const auto& j : select_shard(jobs, Shard{i, n})) seen.insert(j.id);
    }
    const auto all = ids(jobs);
    EXPECT_EQ(seen.size(), all.size()) << n << " shards: a job is in none or in two";
    EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()), std::set<std::string>(all.begin(), all.end()));
  }
}

TEST(SweepShard, AssignmentIsStableUnderReorderingAndGrowth) {
  auto jobs = big_grid();
  std::map<std::string, int> before;
  for (int i = 0; i < 4; ++i) {
    for (const auto& j : select_shard(jobs, Shard{i, 4})) before[j.id] = i;
  }
  std::mt19937 rng(7);
  std::shuffle(jobs.begin(), jobs.end(), rng);
  // A grid written in another order, with another axis value, keeps every old job's shard.
  auto grown = expand_grid(
      parse_sweep("seeds: \"1..6\"\nparameters: {duration: [30, 10, 20, 40], traffic.demand: [3000, 1000, 2000]}\n"));
  grown.insert(grown.end(), jobs.begin(), jobs.end());
  for (int i = 0; i < 4; ++i) {
    for (const auto& j : select_shard(grown, Shard{i, 4})) {
      if (before.count(j.id)) {
        EXPECT_EQ(before[j.id], i) << j.id;
      }
    }
  }
}

TEST(SweepShard, ShardsAreRoughlyBalanced) {
  const auto jobs = big_grid();
  for (int i = 0; i < 3; ++i) {
    const auto n = select_shard(jobs, Shard{i, 3}).size();
    EXPECT_GT(n, 20u) << "shard " << i;  // 36 expected; a hash this skewed would be broken
  }
}

TEST(SweepShellQuote, QuotesOnlyWhatTheShellWouldSplit) {
  EXPECT_EQ(shell_quote("traffic.demand=3000"), "traffic.demand=3000");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote(""), "''");
}

TEST(SweepConfigErrors, HostileJobAndSlurmValuesNameFileLineAndKey) {
  // parse_sweep's head is lines 1-2.
  expect_input_error("seeds: [1]\njob:\n  timeout: 0\n", "t.yaml:5: key 'job.timeout' must be positive (seconds)");
  expect_input_error("seeds: [1]\nslurm: {shards: 0}\n", "t.yaml:4: key 'slurm.shards' must be at least 1");
  expect_input_error("seeds: [1]\nvariants: [cv]\n", "t.yaml:4: key 'variants' applies to command closed-loop only");
  expect_input_error("seedz: [1]\nseeds: [1]\n", "t.yaml:3: unknown key 'seedz'");
}

}  // namespace
}  // namespace trajfuse::sim
