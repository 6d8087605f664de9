// ClosedLoopSimulation driven step by step, as a runner does (closedloop/closed_loop.hpp).
// libsumo holds one simulation per process, so the run happens in a child:
// a death test whose exit code tells which expectation failed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <string>

#include "closedloop/closed_loop.hpp"
#include "closedloop/closed_loop_config.hpp"
#include "scenario/scenario.hpp"
#include "scenario/sim_config.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

// 0 when every step behaves, else the number of the first broken expectation.
int stepped_run(const std::string& out) {
  namespace fs = std::filesystem;
  const Scenario scenario = load_scenario(test::scenario_file("conflict_highway_brake"));
  const SimConfig sim;
  const ClosedLoopConfig config;
  ClosedLoopRunOptions o;
  o.seed = 1;
  o.variant = OnlineVariant::cv;
  o.out_dir = out;
  o.cache_dir = test::test_cache_dir();
  o.duration = 2.0;
  ClosedLoopSimulation run(scenario, sim, config, o);
  const std::int64_t begin = run.time_ms();
  if (!run.is_running()) return 1;
  run.propagate();
  // One propagate is one SUMO step of sim.step_length (0.1 s).
  if (run.time_ms() - begin != 100) return 2;
  int steps = 1;
  while (run.is_running()) {
    run.propagate();
    ++steps;
  }
  // Warm-up plus the 2 s asked for, at 10 steps a second.
  const int expected = static_cast<int>(std::llround((scenario.warmup + 2.0) * 10.0));
  if (steps != expected) return 3;
  if (fs::exists(fs::path(out) / "manifest.json")) return 4;  // nothing looks finished before finish()
  run.finish();
  if (!fs::exists(fs::path(out) / "manifest.json") || !fs::exists(fs::path(out) / "ego.csv")) return 5;
  return 0;
}

TEST(ClosedLoopSimulation, PropagateIsOneSumoStepAndFinishWritesTheManifest) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  test::TempDir dir;
  // The child runs this test again up to here (its own TempDir), so it
  // removes its folder itself: std::exit skips the destructors.
  const std::string out = dir.path().string();
  EXPECT_EXIT(
      {
        const int code = stepped_run(out);
        std::filesystem::remove_all(out);
        std::exit(code);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace trajfuse::sim
