// The saveState look-ahead oracle (`trajfuse closed-loop --oracle-iterations
// 0`, docs/closed_loop.md) on real SUMO runs: where SUMO 1.15 crashed
// (a ramp merger's drift) it runs, where it cannot restore the state
// faithfully (traffic lights) it refuses in one line, and a study passes
// --oracle-iterations on to its oracle runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "predictor/json_io.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

test::CommandResult look_ahead_run(const std::string& scenarios, const std::string& seeds, const std::string& variants,
                                   const std::string& out) {
  std::string files;
  for (std::size_t at = 0; at <= scenarios.size();) {
    const std::size_t comma = std::min(scenarios.find(',', at), scenarios.size());
    files += (files.empty() ? "" : ",") + test::scenario_file(scenarios.substr(at, comma - at));
    at = comma + 1;
  }
  return test::run_cli("closed-loop --scenario " + files + " --seeds " + seeds + " --predictor " + variants +
                       " --oracle-iterations 0 --duration 25 --quiet --cache-dir " + test::test_cache_dir() +
                       " --out " + out);
}

// Before: SIGSEGV inside SUMO's next step (a moveToXY pending at loadState).
TEST(LookAheadCli, TheRampMergersDriftRunsThroughTheLookAhead) {
  TempDir dir;
  const auto r = look_ahead_run("stress_ramp_merge", "1", "oracle", dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = read_json_file(dir.file("metrics.json"));
  EXPECT_EQ(m.at("ego_events").at("ramp_merge").get<int>(), 1);  // the merger came and drifted
  EXPECT_EQ(m.at("oracle_iterations").get<int>(), 0);            // the look-ahead, not the fixed point
  EXPECT_TRUE(fs::exists(dir.file("manifest.json")));
  EXPECT_FALSE(fs::exists(dir.file("oracle_iterations")));
}

// Before: "loading the simulation state ... failed" mid-run (a flow's
// probability saved as 0.00), and with that fixed, lights that never switch.
TEST(LookAheadCli, WithTrafficLightsTheLookAheadIsRefusedInOneLine) {
  TempDir dir;
  const auto r = look_ahead_run("stress_turn_across", "1", "oracle", dir.path().string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(test::newline_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("scenario 'stress_turn_across'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("traffic lights (9 here"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--oracle-iterations N"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.file("manifest.json")));
  EXPECT_FALSE(fs::exists(dir.file("metrics.json")));
}

// Before: the study's runs were started without the flag, and its oracle
// runs iterated to the fixed point (measured: 3 and 2 iterations).
TEST(LookAheadCli, AStudyPassesOracleIterationsToItsOracleRunsAndKeepsTheOthers) {
  TempDir dir;
  const std::string out = dir.path().string();
  const auto r = look_ahead_run("stress_lead_brake,stress_turn_across", "1", "cv,oracle", out);
  EXPECT_EQ(r.exit_code, 3) << r.err;  // the grid's oracle run refused, the study goes on
  EXPECT_NE(r.err.find("stress_turn_across/oracle/seed-1"), std::string::npos) << r.err;
  const std::string lead = out + "/runs/stress_lead_brake/oracle/seed-1";
  const auto m = read_json_file(lead + "/metrics.json");
  EXPECT_EQ(m.at("oracle_iterations").get<int>(), 0);
  EXPECT_FALSE(fs::exists(lead + "/oracle_iterations"));
  for (const char* run : {"stress_lead_brake/cv/seed-1", "stress_turn_across/cv/seed-1", "stress_lead_brake/oracle/seed-1"}) {
    EXPECT_TRUE(fs::exists(out + "/runs/" + run + "/manifest.json")) << run;
  }
  EXPECT_FALSE(fs::exists(out + "/runs/stress_turn_across/oracle/seed-1/manifest.json"));
  const auto study = read_json_file(out + "/closed_loop.json");
  EXPECT_NE(study.at("failed_runs").dump().find("stress_turn_across"), std::string::npos) << study.at("failed_runs");
  EXPECT_EQ(read_json_file(out + "/inputs.json").at("oracle_iterations").get<int>(), 0);
  // Its oracle runs were made with 0: a rerun into the folder with another bound is refused.
  const auto again = test::run_cli("closed-loop --scenario " + test::scenario_file("stress_lead_brake") +
                                   " --seeds 1 --predictor cv,oracle --oracle-iterations 2 --duration 25 --quiet"
                                   " --cache-dir " + test::test_cache_dir() + " --out " + out);
  EXPECT_EQ(again.exit_code, 2) << again.err;
  EXPECT_NE(again.err.find("another --oracle-iterations"), std::string::npos) << again.err;
}

}  // namespace
}  // namespace trajfuse::sim
