// What a state reload (libsumo saveState/loadState, as the look-ahead oracle
// makes after every look-ahead) keeps of a scripted intruder: each kind's
// `restore` hook must re-issue every mode the state does not carry
// (sim/ego_event_script.hpp). A real run of each kind that sets a mode for
// its whole scripted life, once without reloads (the reference) and once
// reloading the state after every tick, the intruder's modes read back with
// libsumo after every step. libsumo holds one simulation per process, so each
// run is a death-test child; the children find the parent's folder in the
// environment (they run this test again up to their own EXPECT_EXIT).
#include <gtest/gtest.h>

#include <libsumo/libsumo.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>

#include "closedloop/closed_loop.hpp"
#include "closedloop/closed_loop_config.hpp"
#include "scenario/scenario.hpp"
#include "scenario/sim_config.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

constexpr const char* kReloadDirEnv = "TRAJFUSE_TEST_EVENT_RELOAD_DIR";
constexpr const char* kIntruder = "ego_conflict_0";

struct IntruderStep {
  int speed_mode = 0, lane_change_mode = 0;
  double accel = 0.0, x = 0.0, y = 0.0;
};

// Runs `scenario` (seed 1, cv, 25 s) in this process; with `reload`, the
// state is saved and loaded back after every tick from 1 s after the ego's
// departure (20 s) on. Writes "t speed_mode lane_change_mode accel x y" for every step
// the intruder is in the network, read after the step (and the reload).
int record_intruder(const std::string& scenario_name, bool reload, const std::string& file, const std::string& run_dir) {
  const Scenario scenario = load_scenario(test::scenario_file(scenario_name));
  const SimConfig sim;
  const ClosedLoopConfig config;
  ClosedLoopRunOptions o;
  o.seed = 1;
  o.variant = OnlineVariant::cv;
  o.out_dir = run_dir;
  o.cache_dir = test::test_cache_dir();
  o.duration = 25.0;
  ClosedLoopSimulation run(scenario, sim, config, o);
  std::ofstream out(file);
  while (run.is_running()) {
    run.propagate();
    const std::int64_t t = run.time_ms();
    if (reload && t >= 21000 && t % 500 == 0) run.reload_state();
    const auto ids = libsumo::Vehicle::getIDList();
    if (std::find(ids.begin(), ids.end(), kIntruder) == ids.end()) continue;
    const auto p = libsumo::Vehicle::getPosition(kIntruder);
    out << t << ' ' << libsumo::Vehicle::getSpeedMode(kIntruder) << ' '
        << libsumo::Vehicle::getLaneChangeMode(kIntruder) << ' ' << libsumo::Vehicle::getAccel(kIntruder) << ' '
        << p.x << ' ' << p.y << '\n';
  }
  run.finish();
  return out ? 0 : 1;
}

std::map<std::int64_t, IntruderStep> read_steps(const std::string& file) {
  std::map<std::int64_t, IntruderStep> steps;
  std::ifstream in(file);
  std::int64_t t = 0;
  IntruderStep s;
  while (in >> t >> s.speed_mode >> s.lane_change_mode >> s.accel >> s.x >> s.y) steps[t] = s;
  return steps;
}

bool is_scripted(const IntruderStep& s) { return s.speed_mode != 31 || s.lane_change_mode != 1621; }

TEST(EventReload, AfterEveryReloadTheScriptedIntrudersHaveTheModesOfARunWithoutReloads) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  std::optional<test::TempDir> own;
  std::string dir;
  if (const char* given = std::getenv(kReloadDirEnv)) {
    dir = given;  // a child: the parent's folder
  } else {
    own.emplace();
    dir = own->path().string();
    ::setenv(kReloadDirEnv, dir.c_str(), 1);
  }
  // turn_across and pull_out across keep no lane changes and their speed
  // mode from departure to release, ramp_merge its speed mode through its
  // drift; pull_out across (6 m/s^2) and the red-light runner (6 m/s^2) keep
  // their lifted acceleration limit.
  const char* scenarios[] = {"stress_turn_across", "stress_pull_out", "stress_ramp_merge", "stress_red_light_runner"};
  for (const char* name : scenarios) {
    for (const bool reload : {false, true}) {
      const std::string tag = std::string(name) + (reload ? ".reload" : ".plain");
      EXPECT_EXIT(std::exit(record_intruder(name, reload, dir + "/" + tag + ".txt", dir + "/" + tag)),
                  ::testing::ExitedWithCode(0), "")
          << tag;
    }
  }
  ::unsetenv(kReloadDirEnv);
  for (const char* name : scenarios) {
    const auto plain = read_steps(dir + "/" + name + ".plain.txt");
    const auto reloaded = read_steps(dir + "/" + name + ".reload.txt");
    // What the intruder has while scripted without reloads (its modes
    // differ from SUMO's defaults from its departure to its release).
    std::set<std::tuple<int, int, double>> expected;
    for (const auto& [t, s] : plain) {
      if (is_scripted(s)) expected.insert({s.speed_mode, s.lane_change_mode, s.accel});
    }
    ASSERT_FALSE(expected.empty()) << name << ": the reference run has no scripted intruder";
    // Its steps are compared with that set, not time by time (a release or
    // a phase may come a step apart where the trajectories differ).
    int scripted = 0, after_reload = 0, differing = 0;
    double largest_gap = 0.0;
    for (const auto& [t, s] : reloaded) {
      if (!is_scripted(s)) continue;
      ++scripted;
      if (t >= 21000 && t % 500 == 0) ++after_reload;
      const auto ref = plain.find(t);
      if (ref != plain.end()) largest_gap = std::max(largest_gap, std::hypot(s.x - ref->second.x, s.y - ref->second.y));
      if (expected.count({s.speed_mode, s.lane_change_mode, s.accel})) continue;
      if (++differing <= 3) {
        ADD_FAILURE() << name << " t=" << t << " ms: speed mode " << s.speed_mode << ", lane-change mode "
                      << s.lane_change_mode << ", accel " << s.accel << ": never so without reloads";
      }
    }
    EXPECT_GE(after_reload, 10) << name << ": too few reloads while scripted (" << after_reload << ")";
    // With its modes and its commands for the coming step re-issued, the
    // intruder drives as without reloads: exactly, but for the ramp merger
    // (measured 0.125 m; 0.14-1.05 m for the four before the commanded
    // speeds were re-issued).
    EXPECT_LE(largest_gap, std::string(name) == "stress_ramp_merge" ? 0.5 : 0.0) << name;
    EXPECT_EQ(differing, 0) << name << ": of " << scripted << " scripted steps";
    std::cout << name << ": " << scripted << " scripted steps, " << after_reload
              << " right after a reload; largest position difference to the run without reloads " << largest_gap
              << " m\n";
  }
}

}  // namespace
}  // namespace trajfuse::sim
