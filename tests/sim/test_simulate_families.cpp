// Each built-in family, run for a short simulated time through the real
// `trajfuse simulate`, produces what the family is for: its characteristic
// regime is at least 5 % of its samples (issue 3, "Show it").
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "formats/tracks_csv.hpp"
#include "predictor/sample.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

using namespace test;

struct FamilyRun {
  TempDir out;
  nlohmann::json manifest;
};

// Runs one family with its default parameters for `duration` recorded seconds.
std::unique_ptr<FamilyRun> run_family(const std::string& family, int duration, int seed = 1) {
  auto run = std::make_unique<FamilyRun>();
  const auto r = simulate("--scenario " + scenario_file(family) + " --seed " + std::to_string(seed) +
                          " --duration " + std::to_string(duration) + " --out " + run->out.path().string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return nullptr;
  run->manifest = manifest(run->out);
  return run;
}

double turn_share(const nlohmann::json& m) { return regime_share(m, "left") + regime_share(m, "right"); }

// What every run's folder must hold, consistent with its manifest.
void expect_complete_outputs(const FamilyRun& run) {
  const auto& m = run.manifest;
  EXPECT_EQ(m["format"], "trajfuse.simulate/1");
  EXPECT_EQ(m["samples"], "trajfuse.samples/1");
  EXPECT_EQ(m["sumo"]["version"], "SUMO 1.15.0");
  EXPECT_EQ(m["provenance"]["config_hash"].get<std::string>().size(), 64u);
  EXPECT_TRUE(m["provenance"].contains("git_commit"));
  const TrackSet tracks = read_tracks_csv(run.out.file("tracks.csv"));
  EXPECT_EQ(count_points(tracks), m["counts"]["track_points"].get<std::size_t>());
  const auto samples = read_samples(run.out.file("samples.jsonl"));
  EXPECT_EQ(samples.size(), m["counts"]["samples"].get<std::size_t>());
  std::size_t by_regime = 0;
  for (const auto& [name, n] : m["counts"]["regimes"]["counts"].items()) by_regime += n.get<std::size_t>();
  EXPECT_EQ(by_regime, samples.size());
  EXPECT_GT(samples.size(), 500u);
  EXPECT_TRUE(std::filesystem::is_regular_file(run.out.file("timing.json")));
}

TEST(SimulateFamilies, HighwayWithHardBrakingYieldsDecelSamples) {
  auto run = run_family("highway", 60);
  ASSERT_TRUE(run);
  expect_complete_outputs(*run);
  EXPECT_GE(regime_share(run->manifest, "decel"), 0.05);
  EXPECT_GT(run->manifest["events"]["stressors"]["hard_braking"].get<int>(), 0);
  EXPECT_GT(run->manifest["events"]["stressors"]["acceleration_bursts"].get<int>(), 0);
  // The injected braking is harder than any the car-following model asks for (4.5 m/s^2).
  double hardest = 0.0;
  for (const auto& tr : read_tracks_csv(run->out.file("tracks.csv"))) {
    for (const auto& p : tr.points) hardest = std::min(hardest, p.accel.value_or(0.0));
  }
  EXPECT_LT(hardest, -5.0);
  EXPECT_GE(hardest, -9.0 - 1e-9);  // never beyond the emergency deceleration
}

TEST(SimulateFamilies, StopAndGoHasQueuesAndDecelSamples) {
  auto run = run_family("stop_and_go", 60);
  ASSERT_TRUE(run);
  expect_complete_outputs(*run);
  EXPECT_GE(regime_share(run->manifest, "decel"), 0.05);
  EXPECT_GE(regime_share(run->manifest, "accel"), 0.05);
  // Upstream of the lane drop vehicles crawl although the limit is 27.8 m/s.
  int slow = 0;
  for (const auto& tr : read_tracks_csv(run->out.file("tracks.csv"))) {
    for (const auto& p : tr.points) slow += p.edge == "upstream" && p.speed.value_or(99.0) < 5.0;
  }
  EXPECT_GT(slow, 20);
}

TEST(SimulateFamilies, OnrampMergeRampVehiclesAccelerate) {
  auto run = run_family("onramp_merge", 60);
  ASSERT_TRUE(run);
  expect_complete_outputs(*run);
  EXPECT_GE(regime_share(run->manifest, "accel"), 0.05);
  std::map<std::string, int> accel_by_origin;
  for (const auto& s : read_samples(run->out.file("samples.jsonl"))) {
    if (s.regime == "accel") ++accel_by_origin[s.agent.substr(0, 4)];
  }
  EXPECT_GT(accel_by_origin["ramp"], 10);  // merging vehicles accelerating onto the main road
}

TEST(SimulateFamilies, UrbanGridYieldsLeftAndRightTurns) {
  auto run = run_family("urban_grid", 90);
  ASSERT_TRUE(run);
  expect_complete_outputs(*run);
  EXPECT_GE(turn_share(run->manifest), 0.05);
  EXPECT_GT(run->manifest["counts"]["regimes"]["counts"]["left"].get<int>(), 0);
  EXPECT_GT(run->manifest["counts"]["regimes"]["counts"]["right"].get<int>(), 0);
  // Approaching a junction, the map shows every way on: straight, left and right.
  std::size_t most = 0;
  for (const auto& s : read_samples(run->out.file("samples.jsonl"))) {
    std::size_t junction_lanes = 0;
    for (const auto& lane : s.map) junction_lanes += !lane.lane.empty() && lane.lane[0] == ':';
    most = std::max(most, junction_lanes);
  }
  EXPECT_GE(most, 3u);
}

TEST(SimulateFamilies, CurvesYieldTurnsOfBothSigns) {
  auto run = run_family("curves", 60);
  ASSERT_TRUE(run);
  expect_complete_outputs(*run);
  EXPECT_GE(turn_share(run->manifest), 0.05);
  EXPECT_GE(regime_share(run->manifest, "left"), 0.02);
  EXPECT_GE(regime_share(run->manifest, "right"), 0.02);
}

TEST(SimulateFamilies, RoundaboutYieldsTurns) {
  auto run = run_family("roundabout", 60);
  ASSERT_TRUE(run);
  expect_complete_outputs(*run);
  EXPECT_GE(turn_share(run->manifest), 0.05);
  // Circulating is a left turn, entering and leaving are right turns.
  EXPECT_GT(run->manifest["counts"]["regimes"]["counts"]["left"].get<int>(), 0);
  EXPECT_GT(run->manifest["counts"]["regimes"]["counts"]["right"].get<int>(), 0);
}

}  // namespace
}  // namespace trajfuse::sim
