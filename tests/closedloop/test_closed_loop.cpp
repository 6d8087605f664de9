// Closed-loop runs with real libsumo, each a real subprocess of the CLI
// (`trajfuse closed-loop` with one scenario, seed and variant runs that one
// simulation in its own process): libsumo keeps state between simulations of
// one process, so a test never runs two in-process (docs/architecture.md). The
// tests read the run folder (metrics.json, ego.csv, collisions.csv).
// Short runs: the ego departs at 20 s (the warm-up), its scripted conflict
// comes 4-6 s after that and the intruder needs a few seconds to get there,
// so the runs that need the conflict simulate 25 s after the warm-up.
// The seeds named below were measured (docs/closed_loop.md "Conflict
// scenarios with none"); the assertions are what the scenario is for.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "predictor/json_io.hpp"
#include "closedloop/closed_loop.hpp"
#include "closedloop/closed_loop_config.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

using test::TempDir;

struct EgoCsvRow {
  double t, x, y, speed, accel, commanded, nominal, chosen;
};

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) f.push_back(cell);
  return f;
}

std::vector<EgoCsvRow> read_ego_csv(const std::string& path) {
  std::stringstream in(test::read_file(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, kEgoCsvHeader);
  std::vector<EgoCsvRow> rows;
  while (std::getline(in, line)) {
    const auto f = cells(line);
    if (f.size() != 12) {
      ADD_FAILURE() << path << ": bad line " << line;
      continue;
    }
    rows.push_back({std::stod(f[0]), std::stod(f[2]), std::stod(f[3]), std::stod(f[5]), std::stod(f[6]), std::stod(f[7]),
                    std::stod(f[8]), std::stod(f[9])});
  }
  return rows;
}

// Data lines of collisions.csv whose involves_ego column is true.
int ego_collision_lines(const std::string& path) {
  std::stringstream in(test::read_file(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, kCollisionsCsvHeader);
  int n = 0;
  while (std::getline(in, line)) {
    const auto f = cells(line);
    if (f.size() == 7 && (f[6] == "true" || f[6] == "1")) ++n;
  }
  return n;
}

// `trajfuse closed-loop` for one scenario, seed and variant into `out`.
test::CommandResult closed_loop(const std::string& scenario_path, int seed, const std::string& variant,
                                const std::string& out, double duration, const std::string& extra = "") {
  return test::run_cli("closed-loop --scenario " + scenario_path + " --seeds " + std::to_string(seed) +
                       " --predictor " + variant + " --out " + out + " --duration " + std::to_string(duration) +
                       " --cache-dir " + test::test_cache_dir() + " --quiet " + extra);
}

// One finished run: exit 0, a manifest (written last), its metrics.
nlohmann::json finished_run(const std::string& scenario, int seed, const std::string& variant, const TempDir& dir,
                            double duration) {
  const auto r = closed_loop(test::scenario_file(scenario), seed, variant, dir.path().string(), duration);
  EXPECT_EQ(r.exit_code, 0) << scenario << " seed " << seed << " " << variant << ": " << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("manifest.json"))) << r.err;
  if (!std::filesystem::exists(dir.file("metrics.json"))) return nlohmann::json::object({{"collisions", -1}});
  return read_json_file(dir.file("metrics.json"));
}

int collisions(const nlohmann::json& m) { return m.at("collisions").get<int>(); }

TEST(ClosedLoop, EgoSpeedFollowsTrajfuseCommands) {
  TempDir dir;
  const auto m = finished_run("conflict_highway_cut_in", 1, "cv", dir, 15.0);
  const auto rows = read_ego_csv(dir.file("ego.csv"));
  ASSERT_GT(rows.size(), 50u);  // 15 s minus the 0.1 s of departure, one row per 0.1 s
  const ClosedLoopConfig c;
  const double dt = c.control_step;
  int compared = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    if (std::abs(rows[k].t - rows[k - 1].t - dt) > 1e-9) continue;  // consecutive control steps only
    ++compared;
    // Speed mode 32 (no safe speed, no acceleration limits of SUMO): the
    // speed SUMO reports one control step later is the one trajfuse commanded.
    EXPECT_NEAR(rows[k].speed, rows[k - 1].commanded, 1e-6) << "t=" << rows[k].t;
    // And the command moves the speed by at most one step of the planner's limits.
    EXPECT_LE(rows[k].commanded - rows[k].speed, c.planner.max_accel * dt + 1e-9) << "t=" << rows[k].t;
    EXPECT_GE(rows[k].commanded - rows[k].speed, -c.planner.emergency_decel * dt - 1e-9) << "t=" << rows[k].t;
  }
  EXPECT_GT(compared, 50);
  EXPECT_EQ(m["format"], kClosedLoopMetricsFormat);
  EXPECT_EQ(m["egos"], 1);
  // The ego drove near its lane's 30 m/s most of the 15 s.
  EXPECT_GT(m["ego_distance_m"].get<double>(), 200.0);
  const auto man = read_json_file(dir.file("manifest.json"));
  EXPECT_EQ(man["format"], kClosedLoopRunFormat);
  EXPECT_EQ(man["variant"], "cv");
  EXPECT_EQ(man["seed"], 1);
  for (const auto& f : man["sumo_inputs"]) {
    EXPECT_TRUE(std::filesystem::exists(dir.file("inputs/" + f.get<std::string>()))) << f;
  }
}

// Ticks of tracks.csv at which `other` is in the ego's lane and ahead of it
// (x grows along the highway): evidence that a cut-in really happened.
int ticks_ahead_in_ego_lane(const std::string& tracks_csv, const std::string& ego, const std::string& other) {
  std::stringstream in(test::read_file(tracks_csv));
  std::string line;
  std::getline(in, line);
  const auto header = cells(line);
  auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t agent = col("agent"), t = col("t"), x = col("x"), lane = col("lane");
  EXPECT_LT(lane, header.size()) << line;
  std::map<std::string, std::pair<double, std::string>> ego_at, other_at;  // by time text
  while (std::getline(in, line)) {
    const auto f = cells(line);
    if (f.size() != header.size()) continue;
    if (f[agent] == ego) ego_at[f[t]] = {std::stod(f[x]), f[lane]};
    if (f[agent] == other) other_at[f[t]] = {std::stod(f[x]), f[lane]};
  }
  int n = 0;
  for (const auto& [time, e] : ego_at) {
    const auto o = other_at.find(time);
    if (o != other_at.end() && o->second.second == e.second && o->second.first > e.first) ++n;
  }
  return n;
}

// Warned ticks of one (ego, other) pair in ticks.csv.
int warned_ticks(const std::string& ticks_csv, const std::string& other) {
  std::stringstream in(test::read_file(ticks_csv));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, kTicksCsvHeader);
  int n = 0;
  while (std::getline(in, line)) {
    const auto f = cells(line);
    if (f.size() == 7 && f[2] == other && f[6] == "1") ++n;
  }
  return n;
}

// A car runs its red light across the ego's path. `none` predicts it standing
// where it is, outside the ego's lane, so the ego sees no conflict and drives
// into it; ekf_mean extrapolates it across and slows in time. Seed 1 measured
// (--duration 25): none 1 ego collision, ekf_mean 0 with warnings on the
// runner and its plan capped below the nominal law.
TEST(ClosedLoop, NoneCrashesIntoTheRedLightRunnerThatEkfMeanAvoids) {
  TempDir none_dir, ekf_dir;
  const auto none = finished_run("conflict_urban_red_light", 1, "none", none_dir, 25.0);
  EXPECT_GE(collisions(none), 1) << none.dump();
  EXPECT_EQ(ego_collision_lines(none_dir.file("collisions.csv")), collisions(none));
  EXPECT_EQ(warned_ticks(none_dir.file("ticks.csv"), "ego_conflict_0"), 0);
  const auto ekf = finished_run("conflict_urban_red_light", 1, "ekf_mean", ekf_dir, 25.0);
  EXPECT_EQ(collisions(ekf), 0) << ekf.dump();
  EXPECT_EQ(ekf["ego_events"]["red_light_runner"].get<int>(), 1);
  // Avoided, not spared: it was warned about the runner and held back.
  EXPECT_GE(warned_ticks(ekf_dir.file("ticks.csv"), "ego_conflict_0"), 1);
  int capped = 0;
  for (const auto& row : read_ego_csv(ekf_dir.file("ego.csv"))) capped += row.chosen < row.nominal - 1e-9 ? 1 : 0;
  EXPECT_GE(capped, 1);
}

// The scripted hard braking (a car cuts in 3 m ahead and brakes at 9 m/s^2):
// `none` crashes into it; the oracle, which knows the others' futures (the
// recorded-truth fixed point, closedloop/oracle_truth.hpp), brakes before the cut-in
// and does not. That its forecasts were the truth is checked here from the
// files, not taken from its own metric alone: the intruder's recorded track in
// the truth run equals the one in the final run at every common time.
TEST(ClosedLoop, AnOracleAvoidsTheScriptedHardBrakingCrashThatNoneDoesNot) {
  TempDir none_dir, oracle_dir;
  const auto none = finished_run("conflict_highway_brake", 3, "none", none_dir, 25.0);
  EXPECT_GE(collisions(none), 1) << none.dump();
  const auto oracle = finished_run("conflict_highway_brake", 3, "oracle", oracle_dir, 25.0);
  EXPECT_EQ(collisions(oracle), 0) << oracle.dump();
  EXPECT_EQ(oracle["ego_events"]["cut_in"].get<int>(), 1);
  EXPECT_GE(ticks_ahead_in_ego_lane(oracle_dir.file("tracks.csv"), "ego", "ego_conflict_0"), 4);
  EXPECT_GE(oracle["hard_brakes"].get<int>(), 1);  // it avoided the crash by braking, it was not spared it
  EXPECT_LE(oracle["oracle_max_error_m"].get<double>(), 1e-3);
  EXPECT_GE(oracle["oracle_iterations"].get<int>(), 2);  // the `none` run's truth alone was not the truth

  const auto manifest = read_json_file(oracle_dir.file("manifest.json"));
  const std::string truth_dir = manifest["provenance"]["oracle_truth"].get<std::string>();
  ASSERT_TRUE(std::filesystem::exists(truth_dir + "/tracks.csv")) << truth_dir;
  const auto by_time = [](const std::string& path, const std::string& agent) {
    std::map<std::string, std::pair<double, double>> out;
    std::stringstream in(test::read_file(path));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      const auto f = cells(line);
      if (f.size() >= 6 && f[2] == agent) out[f[3]] = {std::stod(f[4]), std::stod(f[5])};
    }
    return out;
  };
  const auto truth = by_time(truth_dir + "/tracks.csv", "ego_conflict_0");
  const auto lived = by_time(oracle_dir.file("tracks.csv"), "ego_conflict_0");
  ASSERT_GE(lived.size(), 10u);
  int common = 0;
  for (const auto& [t, p] : lived) {
    const auto q = truth.find(t);
    if (q == truth.end()) continue;
    ++common;
    EXPECT_NEAR(q->second.first, p.first, 1e-3) << "t=" << t;
    EXPECT_NEAR(q->second.second, p.second, 1e-3) << "t=" << t;
  }
  EXPECT_EQ(common, static_cast<int>(lived.size()));
}

// Each conflict scenario really produces a collision of an ego that trusts
// `none`, on the seed named here (measured with --duration 25 over seeds 1..3,
// docs/closed_loop.md "What the tests show").
TEST(ClosedLoop, EachConflictScenarioCrashesAnEgoThatTrustsNone) {
  struct Case {
    const char* scenario;
    int seed;
  };
  for (const Case& c : {Case{"conflict_highway_brake", 3}, Case{"conflict_highway_cut_in", 2},
                        Case{"conflict_merge_cut_in", 3}, Case{"conflict_urban_red_light", 1}}) {
    TempDir dir;
    const auto m = finished_run(c.scenario, c.seed, "none", dir, 25.0);
    EXPECT_GE(collisions(m), 1) << c.scenario << " seed " << c.seed << ": " << m.dump();
    EXPECT_EQ(ego_collision_lines(dir.file("collisions.csv")), collisions(m)) << c.scenario;
  }
}

TEST(ClosedLoop, VehiclesRemovedAfterACollisionDoNotStopTheLoop) {
  // The braking scenario with SUMO removing collided vehicles: the ego vanishes mid-run.
  TempDir dir, out;
  std::string text = test::read_file(test::scenario_file("conflict_highway_brake"));
  const std::string warn = "collisions: {action: warn";
  const auto at = text.find(warn);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, warn.size(), "collisions: {action: remove");
  const std::string scenario = dir.file("conflict_highway_brake.yaml");
  test::write_file(scenario, text);
  const auto r = closed_loop(scenario, 3, "none", out.path().string(), 25.0);  // seed 3: none collides
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = read_json_file(out.file("metrics.json"));
  EXPECT_GE(collisions(m), 1) << m.dump();
  // The ego was removed: its rows stop, the run still ran to its end and wrote everything.
  const auto rows = read_ego_csv(out.file("ego.csv"));
  ASSERT_FALSE(rows.empty());
  const auto man = read_json_file(out.file("manifest.json"));
  EXPECT_EQ(man["format"], kClosedLoopRunFormat);
  const auto timing = read_json_file(out.file("timing.json"));
  EXPECT_GT(timing["simulated_seconds"].get<double>(), rows.back().t - rows.front().t + 1.0);
  EXPECT_GT(std::filesystem::file_size(out.file("tracks.csv")), 100u);
}

TEST(ClosedLoop, APredictorErrorFailsTheRunNamingVariantAndTime) {
  TempDir dir, out;
  // An external predictor that shakes hands, then answers garbage to the first prediction request.
  const std::string script = dir.file("garbage.py");
  test::write_file(script,
                   "import json, sys\n"
                   "for line in sys.stdin:\n"
                   "    if json.loads(line).get('type') == 'hello':\n"
                   "        print(json.dumps({'protocol': 'trajfuse.external/1'}), flush=True)\n"
                   "    else:\n"
                   "        print('garbage', flush=True)\n");
  const auto r = closed_loop(test::scenario_file("conflict_highway_cut_in"), 1, "external", out.path().string(), 15.0,
                             "--external '/usr/bin/python3 " + script + "'");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("trajfuse closed-loop: runtime failure:"), std::string::npos) << r.err;  // apps/main.cpp, exit 3
  EXPECT_NE(r.err.find("variant external"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("conflict_highway_cut_in"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("answered garbage"), std::string::npos) << r.err;
  // The first prediction is asked for when the ego has neighbours, after its departure at 20 s.
  const auto t = r.err.find("t=");
  ASSERT_NE(t, std::string::npos) << r.err;
  EXPECT_GE(std::stod(r.err.substr(t + 2)), 20.0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out.file("manifest.json")));  // not a finished run
}

TEST(ClosedLoop, APredictorThatDiesAtOnceFailsTheRunNamingTheVariant) {
  TempDir out;
  const auto r = closed_loop(test::scenario_file("conflict_highway_cut_in"), 1, "external", out.path().string(), 15.0,
                             "--external \"sh -c 'exit 7'\"");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("variant external"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("handshake"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out.file("manifest.json")));
}

TEST(ClosedLoop, ReplayingTheEgoCommandsReproducesItsTrajectory) {
  TempDir first, second;
  finished_run("conflict_highway_cut_in", 1, "cv", first, 15.0);
  // Headless replay: scenario, seed and config from the run folder, the ego's speeds from its ego.csv.
  const auto r = test::run_cli("closed-loop --replay " + first.path().string() + " --out " + second.path().string() +
                               " --cache-dir " + test::test_cache_dir());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = read_json_file(second.file("metrics.json"));
  EXPECT_EQ(m["replayed"], true);
  EXPECT_EQ(m["replay_missing_commands"], 0);
  const auto a = read_ego_csv(first.file("ego.csv")), b = read_ego_csv(second.file("ego.csv"));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 50u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_DOUBLE_EQ(a[k].t, b[k].t) << k;
    EXPECT_DOUBLE_EQ(a[k].x, b[k].x) << k;
    EXPECT_DOUBLE_EQ(a[k].y, b[k].y) << k;
    EXPECT_DOUBLE_EQ(a[k].commanded, b[k].commanded) << k;
  }
}

}  // namespace
}  // namespace trajfuse::sim

namespace trajfuse::sim {
namespace {

// Bad closed-loop requests are refused before any simulation, exit 2, one line naming the cause.
TEST(ClosedLoop, AScriptedEgoSpeedOrAnOracleTruthForAnotherVariantIsABadRequest) {
  TempDir dir;
  const auto scripted = closed_loop(test::scenario_file("ego_platoon"), 1, "cv", dir.file("a"), 5.0);
  EXPECT_EQ(scripted.exit_code, 2) << scripted.err;
  EXPECT_NE(scripted.err.find("ego.speed_profile"), std::string::npos) << scripted.err;
  const auto truth = closed_loop(test::scenario_file("conflict_highway_brake"), 1, "cv", dir.file("b"), 5.0,
                                 "--oracle-truth " + dir.path().string());
  EXPECT_EQ(truth.exit_code, 2) << truth.err;
  EXPECT_NE(truth.err.find("--oracle-truth"), std::string::npos) << truth.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("b/manifest.json")));
}


TEST(ClosedLoop, TheRunUsesTheGivenSimConfig) {
  TempDir dir;
  // A lane map of 40 m instead of the built-in 50 m: the run's resolved settings say so.
  test::write_file(dir.file("sim.yaml"), "map:\n  range: 40.0\n");
  const auto r = closed_loop(test::scenario_file("conflict_highway_brake"), 1, "cv", dir.file("run"), 1.0,
                             "--sim-config " + dir.file("sim.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto man = read_json_file(dir.file("run/manifest.json"));
  EXPECT_EQ(man["resolved"]["sim"]["map"]["range"].get<double>(), 40.0);
  EXPECT_EQ(man["provenance"]["sim_config_file"], dir.file("sim.yaml"));
  // Samples 1 s apart cannot be the 0.5 s tick's: the file is read, and refused.
  test::write_file(dir.file("slow.yaml"), "windows:\n  dt: 1.0\n  stride: 1.0\n");
  const auto bad = closed_loop(test::scenario_file("conflict_highway_brake"), 1, "cv", dir.file("bad"), 1.0,
                               "--sim-config " + dir.file("slow.yaml"));
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("the samples' dt (1 s)"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace trajfuse::sim
