// `trajfuse closed-loop` end to end on a real conflict scenario, shortened:
// child processes two at a time, the study folder with its manifest last,
// resuming that keeps finished runs, a failing run named with the command
// that reruns it while the others are kept (exit 3), validation before any
// run starts (exit 2), and the headless replay of a recorded run.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "predictor/json_io.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

namespace fs = std::filesystem;
using namespace test;

const std::string kScenario = "conflict_urban_red_light";

// 25 s recorded after the scenario's warm-up: the ego reaches junction r1c1
// and the red-light runner within it, and `none` collides with it on seeds 1
// and 2 (docs/closed_loop.md "What the tests show").
CommandResult closed_loop(const std::string& args) {
  return run_cli("closed-loop --scenario " + scenario_file(kScenario) + " --duration 25 --cache-dir " +
                 test_cache_dir() + " --quiet " + args);
}

std::string run_path(const TempDir& dir, const std::string& variant, int seed) {
  return dir.file("out/runs/" + kScenario + "/" + variant + "/seed-" + std::to_string(seed));
}

fs::file_time_type mtime(const std::string& path) { return fs::last_write_time(path); }

TEST(ClosedLoopStudyCli, RunsChildrenAggregatesWritesTheManifestLastAndResumes) {
  TempDir dir;
  const std::string args = "--seeds 1..2 --predictor none,cv --jobs 2 --out " + dir.file("out");
  const auto r = closed_loop(args);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("4 runs (0 kept from before, 4 run now, 0 failed)"), std::string::npos) << r.out;

  const std::string out = dir.file("out");
  for (const char* f : {"closed_loop.json", "events.csv", "closed_loop.md", "closed_loop.html", "inputs.json",
                        "timing.json", "manifest.json"}) {
    EXPECT_TRUE(fs::is_regular_file(out + "/" + f)) << f;
  }
  // manifest.json last: no file of the study or of its runs is newer.
  const auto manifest_time = mtime(out + "/manifest.json");
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (e.is_regular_file()) {
      EXPECT_LE(e.last_write_time(), manifest_time) << e.path();
    }
  }
  const auto m = read_json_file(out + "/manifest.json");
  EXPECT_EQ(m["format"], "trajfuse.closed_loop_study/1");
  EXPECT_EQ(m["runs"].size(), 4u);
  for (const auto& run : m["runs"]) {
    EXPECT_TRUE(run["complete"].get<bool>()) << run;
  }

  // The totals are the runs' own metrics summed (computed here from their files).
  const auto j = read_json_file(out + "/closed_loop.json");
  for (const auto& res : j["results"]) {
    const std::string v = res["variant"];
    double collisions = 0, hard = 0, distance = 0;
    for (int seed : {1, 2}) {
      const auto rm = read_json_file(run_path(dir, v, seed) + "/metrics.json");
      collisions += rm["collisions"].get<double>();
      hard += rm["hard_brakes"].get<double>();
      distance += rm["ego_distance_m"].get<double>();
    }
    ASSERT_GT(distance, 0.0) << v;
    EXPECT_EQ(res["runs"], 2) << v;
    EXPECT_EQ(res["collisions"].get<double>(), collisions) << v;
    EXPECT_NEAR(res["collisions_per_100km"].get<double>(), collisions / distance * 1e5, 1e-9) << v;
    EXPECT_NEAR(res["hard_brakes_per_100km"].get<double>(), hard / distance * 1e5, 1e-9) << v;
  }
  // `none` crashes into the red-light runner on some seed: the scenario measures something.
  EXPECT_GE(j["results"][0]["collisions"].get<int>(), 1);
  EXPECT_TRUE(fs::is_regular_file(out + "/figures/encounter_" + kScenario + ".svg"));

  // Rerun: every run is kept, the aggregate is byte-identical.
  const std::string json_before = read_file(out + "/closed_loop.json");
  const std::string events_before = read_file(out + "/events.csv");
  const auto kept_time = mtime(run_path(dir, "cv", 1) + "/manifest.json");
  const auto again = closed_loop(args);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("(4 kept from before, 0 run now, 0 failed)"), std::string::npos) << again.out;
  EXPECT_EQ(mtime(run_path(dir, "cv", 1) + "/manifest.json"), kept_time);
  EXPECT_EQ(read_file(out + "/closed_loop.json"), json_before);

  // An interrupted run (no manifest) is redone, and the same seed gives the same numbers.
  fs::remove(run_path(dir, "none", 2) + "/manifest.json");
  const auto resumed = closed_loop(args);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("(3 kept from before, 1 run now, 0 failed)"), std::string::npos) << resumed.out;
  EXPECT_EQ(read_file(out + "/closed_loop.json"), json_before);
  EXPECT_EQ(read_file(out + "/events.csv"), events_before);
}

TEST(ClosedLoopStudyCli, AFailingRunIsNamedWithItsRerunCommandAndTheOthersAreKept) {
  TempDir dir;
  // An external predictor that dies at its handshake: every external run fails.
  const auto r = closed_loop("--seeds 1..2 --predictor none,external --external \"sh -c 'exit 7'\" --jobs 2 --out " +
                             dir.file("out"));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const std::string label = "run " + kScenario + "/external/seed-1 failed";
  const auto at = r.err.find(label);
  ASSERT_NE(at, std::string::npos) << r.err;
  const std::string line = r.err.substr(at, r.err.find('\n', at) - at);
  EXPECT_NE(line.find("exit 3"), std::string::npos) << line;
  EXPECT_NE(line.find("exit status 7"), std::string::npos) << line;  // the child's own error line
  const auto cmd_at = line.find("rerun: ");
  ASSERT_NE(cmd_at, std::string::npos) << line;
  const std::string rerun = line.substr(cmd_at + 7);
  EXPECT_NE(rerun.find("--predictor external"), std::string::npos) << rerun;
  EXPECT_NE(rerun.find("--out " + run_path(dir, "external", 1)), std::string::npos) << rerun;
  EXPECT_NE(r.err.find("2 of 4 runs failed"), std::string::npos) << r.err;

  // The other runs finished and are aggregated; the failed ones are named.
  EXPECT_TRUE(fs::is_regular_file(run_path(dir, "none", 1) + "/manifest.json"));
  EXPECT_TRUE(fs::is_regular_file(run_path(dir, "none", 2) + "/manifest.json"));
  EXPECT_FALSE(fs::is_regular_file(run_path(dir, "external", 1) + "/manifest.json"));
  const auto j = read_json_file(dir.file("out/closed_loop.json"));
  EXPECT_EQ(j["failed_runs"], nlohmann::json::array({kScenario + "/external/seed-1", kScenario + "/external/seed-2"}));
  EXPECT_EQ(j["results"][0]["runs"], 2);
  EXPECT_TRUE(fs::is_regular_file(dir.file("out/manifest.json")));

  // The printed command reruns exactly that run (and fails the same way).
  const auto again = run_command(rerun);
  EXPECT_EQ(again.exit_code, 3) << again.err;
  EXPECT_NE(again.err.find("external predictor"), std::string::npos) << again.err;
  EXPECT_EQ(newline_count(again.err), 1) << again.err;
}

TEST(ClosedLoopStudyCli, UnusableInputsAreBadInputBeforeAnyRunStarts) {
  TempDir dir;
  const std::string out = " --out " + dir.file("out");
  struct Case {
    std::string args, expected;
  } cases[] = {
      {"--seeds 1..2 --predictor cv,fused", "--baseline-checkpoint"},
      {"--seeds 1..2 --predictor cv --fusion-checkpoint " + dir.file("f.json"), "--fusion-checkpoint: given, but no variant uses it"},
      {"--seeds 1..2 --predictor external", "--external"},
      {"--seeds 5..2 --predictor cv", "--seeds: '5..2'"},
      {"--seeds 1..x --predictor cv", "--seeds: '1..x'"},
      {"--seeds 1..2 --predictor cv,magic", "magic"},
      {"--seeds 1..2 --predictor cv,cv", "'cv' is given twice"},
      {"--seeds 1..2 --predictor baseline --baseline-checkpoint " + dir.file("missing.json"), "missing.json"},
      {"--seeds 1..2 --predictor cv --jobs 0", "--jobs"},
  };
  for (const auto& c : cases) {
    const auto r = closed_loop(c.args + out);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(newline_count(r.err), 1) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir.file("out/runs"))) << c.args;
  }
  const auto missing = run_cli("closed-loop --scenario " + dir.file("nope.yaml") + " --seeds 1 --predictor cv" + out);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--scenario: file not found"), std::string::npos) << missing.err;
}

TEST(ClosedLoopStudyCli, OneRunRunsInProcessAndItsReplayPlaysTheSameEncounter) {
  TempDir dir;
  const auto r = closed_loop("--seeds 2 --predictor none --out " + dir.file("run"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // One scenario, seed and variant: --out is the run folder itself.
  const auto m = read_json_file(dir.file("run/manifest.json"));
  EXPECT_EQ(m["format"], "trajfuse.closed_loop_run/1");
  EXPECT_FALSE(fs::exists(dir.file("run/closed_loop.json")));

  const auto replay = run_cli("closed-loop --replay " + dir.file("run") + " --out " + dir.file("replay") +
                              " --cache-dir " + test_cache_dir());
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_NE(replay.out.find("largest position difference 0 m"), std::string::npos) << replay.out;
  // The same encounter: the same collisions at the same times, the same traffic.
  EXPECT_EQ(read_file(dir.file("replay/collisions.csv")), read_file(dir.file("run/collisions.csv")));
  EXPECT_EQ(read_file(dir.file("replay/tracks.csv")), read_file(dir.file("run/tracks.csv")));

  const auto bad = run_cli("closed-loop --replay " + dir.file("run") + " --seeds 3 --out " + dir.file("r2"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--replay takes its scenario"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace trajfuse::sim
