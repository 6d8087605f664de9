// A closed-loop study's runs are forks of the study process that call the
// command directly, not new trajfuse processes (common/process.hpp); with
// TRAJFUSE_CHILD_EXEC=1 they are exec'd as before. Real SUMO, real
// processes: both ways give the same files, byte for byte, and each run's
// timing.json says how it started (the oracle's iterations are children of a
// forked child: forks of a fork).
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "common/shell_quote.hpp"
#include "predictor/json_io.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

namespace fs = std::filesystem;
using namespace test;

CommandResult lead_brake_study(const std::string& out, const std::string& env) {
  return run_command(env + shell_quote(cli_path()) + " closed-loop --scenario " + scenario_file("stress_lead_brake") +
                     " --set stressors.ego_events.0.brake_decel=6 --seeds 1..2 --predictor cv,oracle"
                     " --oracle-iterations 2 --duration 15 --jobs 2 --quiet --cache-dir " +
                     test_cache_dir() + " --out " + out);
}

// `text` with every mention of the study folder `root` made the same.
std::string without_root(const std::string& text, const std::string& root) {
  return std::regex_replace(text, std::regex(root), "ROOT");
}

TEST(ForkedRunsCli, ForkedAndExecdRunsWriteTheSameFiles) {
  TempDir dir;
  const std::string forked = dir.file("forked");
  const std::string execd = dir.file("execd");
  const auto a = lead_brake_study(forked, "");
  ASSERT_EQ(a.exit_code, 0) << a.err << a.out;
  const auto b = lead_brake_study(execd, "TRAJFUSE_CHILD_EXEC=1 ");
  ASSERT_EQ(b.exit_code, 0) << b.err << b.out;

  int runs = 0;
  for (const char* variant : {"cv", "oracle"}) {
    for (const char* seed : {"seed-1", "seed-2"}) {
      const std::string run = std::string("/runs/stress_lead_brake/") + variant + "/" + seed;
      ++runs;
      EXPECT_EQ(read_json_file(forked + run + "/timing.json")["process"], "forked") << run;
      EXPECT_EQ(read_json_file(execd + run + "/timing.json")["process"], "exec") << run;
      for (const char* f : {"metrics.json", "ego.csv", "ticks.csv", "tracks.csv", "collisions.csv"}) {
        EXPECT_EQ(read_file(forked + run + "/" + f), read_file(execd + run + "/" + f)) << run << "/" << f;
      }
      EXPECT_EQ(without_root(read_file(forked + run + "/manifest.json"), forked),
                without_root(read_file(execd + run + "/manifest.json"), execd))
          << run;
    }
  }
  EXPECT_EQ(runs, 4);
  // The oracle's iteration that became its truth ran as a fork of the forked run.
  EXPECT_EQ(read_json_file(forked + "/runs/stress_lead_brake/oracle/seed-1/oracle_iterations/1/timing.json")["process"],
            "forked");
  for (const char* f : {"closed_loop.json", "events.csv", "closed_loop.md"}) {
    EXPECT_EQ(without_root(read_file(forked + "/" + f), forked), without_root(read_file(execd + "/" + f), execd)) << f;
  }
}

}  // namespace
}  // namespace trajfuse::sim
