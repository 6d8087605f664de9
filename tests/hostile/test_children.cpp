// A hung child must not hang its parent (issue 17 item 4): a closed-loop
// study whose external predictor never answers ends at its --run-timeout,
// exit 3, with one line naming the run, its log and the exact rerun command,
// and the runs finished before stay as they were. The runner itself (timeouts,
// group kill, interrupts) is tested on plain scripts in tests/common.
#include <chrono>
#include <filesystem>

#include "tests/hostile/hostile_support.hpp"

namespace trajfuse::hostile {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

const std::string kScenario = "conflict_urban_red_light";

std::string scenario() { return test::source_dir() + "/scenarios/" + kScenario + ".yaml"; }
std::string cache() { return std::string(TRAJFUSE_BINARY_DIR) + "/sim-test-cache"; }

std::string closed_loop(const std::string& args) {
  return "closed-loop --scenario " + scenario() + " --duration 5 --cache-dir " + cache() + " --quiet " + args;
}

TEST(HostileChildren, AHungClosedLoopRunEndsAtItsTimeoutNamingItsRerunCommand) {
  TempDir dir;
  const std::string out = dir.file("study");
  // Two finished runs first: they must survive the failing call untouched.
  const auto first = run(closed_loop("--seeds 1..2 --predictor cv --out " + out));
  if (first.err.find("without SUMO") != std::string::npos) GTEST_SKIP() << "built without SUMO";
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string kept = out + "/runs/" + kScenario + "/cv/seed-1/manifest.json";
  const std::string kept_text = test::read_file(kept);
  const auto kept_time = fs::last_write_time(kept);

  // A predictor that reads requests and never answers: each external run
  // would wait for the handshake far longer than the 3 s allowed.
  const std::string script = dir.file("silent.sh");
  test::write_file(script, "#!/bin/sh\nwhile read -r line; do :; done\n");
  fs::permissions(script, fs::perms::owner_all);
  const auto start = std::chrono::steady_clock::now();
  const auto r = run(closed_loop("--seeds 1..2 --predictor cv,external --external " + script +
                                 " --run-timeout 3 --jobs 2 --out " + out));
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_LT(secs, 20.0);  // two runs of 3 s, two at once: nowhere near the predictor's own 20 s handshake limit

  const std::string label = "run " + kScenario + "/external/seed-1 timed out after 3 s (its process group was killed)";
  const auto at = r.err.find(label);
  ASSERT_NE(at, std::string::npos) << r.err;
  const std::string line = r.err.substr(at, r.err.find('\n', at) - at);
  const std::string log = out + "/runs/" + kScenario + "/external/seed-1.log";
  EXPECT_NE(line.find("; log " + log + "; rerun: "), std::string::npos) << line;
  const std::string rerun = line.substr(line.find("rerun: ") + 7);
  EXPECT_NE(rerun.find(" closed-loop --scenario " + scenario() + " --seeds 1 --predictor external"), std::string::npos)
      << rerun;
  EXPECT_NE(rerun.find("--external " + script), std::string::npos) << rerun;
  EXPECT_NE(r.err.find("2 of 4 runs failed"), std::string::npos) << r.err;

  // The finished runs are kept as they were, and aggregated.
  EXPECT_EQ(test::read_file(kept), kept_text);
  EXPECT_EQ(fs::last_write_time(kept), kept_time);
  EXPECT_TRUE(exists(out + "/manifest.json"));
  EXPECT_FALSE(exists(out + "/runs/" + kScenario + "/external/seed-1/manifest.json"));
}

TEST(HostileChildren, ANonPositiveRunTimeoutIsBadInputBeforeAnyRun) {
  TempDir dir;
  const auto r = run(closed_loop("--seeds 1..2 --predictor cv --run-timeout 0 --out " + dir.file("o")));
  if (r.err.find("without SUMO") != std::string::npos) GTEST_SKIP() << "built without SUMO";
  expect_refused(r, {"--run-timeout", "> 0"}, dir.file("o"));
}

}  // namespace
}  // namespace trajfuse::hostile
