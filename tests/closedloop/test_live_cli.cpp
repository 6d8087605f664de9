// `trajfuse live` on a shipped scenario with real libsumo (short runs):
// every vehicle with a full history is predicted every tick (counted here
// independently from `trajfuse simulate`'s tracks of the same seed), the
// outputs are byte-identical across runs and across the two ways of reading
// the states, the fused chain runs on a cv baseline, and bad input leaves no
// output (or the earlier complete one) behind; the pipelined mode (SUMO on
// one thread, the prediction of the tick before on another) writes the same
// bytes as the serial one and fails the same way; a run killed with
// SIGTERM or SIGINT mid-run (live and simulate) exits 3 with one line and
// leaves no staging folder and no output, or the earlier one unchanged.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>

#include "common/process.hpp"
#include "formats/tracks_csv.hpp"
#include "predictor/checkpoint.hpp"
#include "predictor/zstd_stream.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

using namespace test;

constexpr const char* kRun = " --seed 4 --warmup 30 --duration 20 ";

CommandResult live(const std::string& args) {
  return run_cli("live " + args + " --cache-dir " + test_cache_dir() + " --quiet");
}

std::string highway() { return "--scenario " + scenario_file("highway"); }

// The predictions file's lines after the header, decompressed.
std::vector<nlohmann::json> prediction_lines(const std::string& path) {
  auto in = open_input_file(path);
  std::string line;
  std::vector<nlohmann::json> out;
  std::getline(*in, line);
  EXPECT_EQ(nlohmann::json::parse(line)["format"], "trajfuse.live_predictions/1");
  while (std::getline(*in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

// A fusion checkpoint of the default shape with seeded weights (the values
// do not matter here, only that the fused chain runs).
std::string write_fusion_checkpoint(const TempDir& dir) {
  FusionModel m;
  const int F = m.layout().length();
  m.stats.mean.assign(F, 0.0);
  m.stats.std.assign(F, 1.0);
  std::vector<int> sizes = {F};
  sizes.insert(sizes.end(), m.fusion.hidden.begin(), m.fusion.hidden.end());
  sizes.push_back(kNumFusionCandidates);
  m.network = DenseNetwork<double>(sizes);
  m.network.initialize(7);
  m.training.epochs = m.training.best_epoch = 1;
  m.training.train_samples = m.training.heldout_samples = 1;
  m.training.history.push_back(EpochRecord{1, {}, 0.0, 0.0, 0.0});
  save_checkpoint(dir.file("fusion.json"), m);
  return dir.file("fusion.json");
}

TEST(LiveCli, EveryFullHistoryIsPredictedEveryTickAndRunsRepeatBitForBit) {
  TempDir a, b, c, sim;
  ASSERT_EQ(live(highway() + kRun + "--predictor cv --out " + a.path().string()).exit_code, 0);
  ASSERT_EQ(live(highway() + kRun + "--predictor cv --out " + b.path().string()).exit_code, 0);
  const auto sub = live(highway() + kRun + "--predictor cv --state-read subscriptions --out " + c.path().string());
  ASSERT_EQ(sub.exit_code, 0) << sub.err;
  const auto s = simulate(highway() + kRun + "--out " + sim.path().string());
  ASSERT_EQ(s.exit_code, 0) << s.err;

  for (const char* f : {"predictions.jsonl.zst", "summary.json", "warnings.csv", "manifest.json"}) {
    EXPECT_EQ(read_file(a.file(f)), read_file(b.file(f))) << f << " differs between two runs";
  }
  EXPECT_EQ(read_file(a.file("predictions.jsonl.zst")), read_file(c.file("predictions.jsonl.zst")))
      << "getters and subscriptions read different states";

  // Independently: a vehicle piece with points at t, t - 0.5, ..., t - 3.5
  // (8 points, one piece: simulate's tracks split at every gap).
  std::map<std::int64_t, std::size_t> expected;
  for (const auto& tr : read_tracks_csv(sim.file("tracks.csv"))) {
    for (std::size_t k = 7; k < tr.points.size(); ++k) {
      if (tr.points[k].t_ms - tr.points[k - 7].t_ms == 3500) ++expected[tr.points[k].t_ms];
    }
  }
  std::map<std::int64_t, std::size_t> got;
  for (const auto& j : prediction_lines(a.file("predictions.jsonl.zst"))) {
    ++got[std::llround(j["t"].get<double>() * 1000)];
    EXPECT_EQ(j["future"].size(), 6u);
  }
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(got, expected);
  const auto summary = read_json_file(a.file("summary.json"));
  EXPECT_EQ(summary["ticks"], 41);  // 30 s .. 50 s every 0.5 s
  std::size_t total = 0;
  for (const auto& [t, n] : expected) total += n;
  EXPECT_EQ(summary["predictions"], total);
  const auto m = manifest(a);
  EXPECT_EQ(m["format"], "trajfuse.live/1");
  EXPECT_EQ(m["files"]["predictions"]["count"], total);
  const auto timing = read_json_file(a.file("timing.json"));
  for (const char* stage : {"sumo_step", "state_read", "context", "baseline", "candidates", "fusion", "warnings",
                            "output", "all"}) {
    EXPECT_TRUE(timing["stages"].contains(stage)) << stage;
  }
  EXPECT_EQ(timing["per_tick"]["rows"].size(), 41u);
}

TEST(LiveCli, FusedOnACvBaselineWithEgosAndARadius) {
  TempDir ck, all, out;
  const std::string fusion = write_fusion_checkpoint(ck);
  auto r = live(highway() + kRun + "--fusion-checkpoint " + fusion + " --out " + all.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto everyone = prediction_lines(all.file("predictions.jsonl.zst"));
  ASSERT_FALSE(everyone.empty());
  // The first vehicle predicted as the ego: only vehicles within 40 m of it are predicted.
  const std::string ego = everyone.front()["id"];
  r = live(highway() + kRun + "--fusion-checkpoint " + fusion + " --egos " + ego + ",nobody --radius 40 --out " +
           out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto near = prediction_lines(out.file("predictions.jsonl.zst"));
  EXPECT_GT(near.size(), 0u);
  EXPECT_LT(near.size(), everyone.size());
  // Every prediction with egos is one of the all-vehicles run's, bit for bit.
  std::map<std::pair<double, std::string>, nlohmann::json> by_key;
  for (const auto& j : everyone) by_key[{j["t"].get<double>(), j["id"].get<std::string>()}] = j;
  for (const auto& j : near) {
    const auto key = std::make_pair(j["t"].get<double>(), j["id"].get<std::string>());
    EXPECT_EQ(by_key[key], j);
  }
  const auto timing = read_json_file(out.file("timing.json"));
  EXPECT_GT(timing["stages"]["candidates"]["total_s"].get<double>(), 0.0);
  EXPECT_GT(timing["stages"]["fusion"]["total_s"].get<double>(), 0.0);
  EXPECT_EQ(manifest(out)["predictor"]["variant"], "fused");
  EXPECT_EQ(manifest(out)["predictor"]["baseline"], "cv");
}

TEST(LiveCli, BadInputIsExit2AndLeavesNoOutputOrKeepsTheEarlierOne) {
  TempDir dir;
  write_file(dir.file("broken.sumocfg"), "<configuration><input><net-file value=\"nowhere.net.xml\"/></input>");
  const std::string out = dir.file("out");
  auto r = live("--sumocfg " + dir.file("broken.sumocfg") + " --seed 1 --predictor cv --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("SUMO"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // The same error message as simulate's.
  const auto s = simulate("--sumocfg " + dir.file("broken.sumocfg") + " --seed 1 --out " + out);
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_EQ(r.err.substr(r.err.find(": error: ")), s.err.substr(s.err.find(": error: ")));

  std::filesystem::create_directories(out);
  write_file(out + "/manifest.json", "{\"format\": \"trajfuse.live/1\"}\n");  // an earlier complete run
  write_file(out + "/summary.json", "old\n");
  r = live("--sumocfg " + dir.file("broken.sumocfg") + " --seed 1 --predictor cv --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(read_file(out + "/manifest.json"), "{\"format\": \"trajfuse.live/1\"}\n");
  EXPECT_EQ(read_file(out + "/summary.json"), "old\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 2);  // no staging folder left

  EXPECT_EQ(live(highway() + " --seed 1 --predictor cv --frobnicate 3 --out " + out).exit_code, 2);
  EXPECT_EQ(live(highway() + " --seed 1 --out " + out).exit_code, 2);  // fused without a checkpoint
  EXPECT_EQ(live(highway() + " --seed 1 --predictor cv --egos x --out " + out).exit_code, 2);  // no radius
  EXPECT_EQ(live(highway() + " --seed 1 --predictor cv --baseline context_net --predictor baseline --out " + out)
                .exit_code,
            2);
  // SUMO's stepping options: a step that does not divide the 0.5 s tick, an
  // action step that is not a whole number of steps, no threads.
  EXPECT_EQ(live(highway() + " --seed 1 --predictor cv --sumo-step-length 0.3 --out " + out).exit_code, 2);
  EXPECT_EQ(live(highway() + " --seed 1 --predictor cv --action-step-length 0.25 --out " + out).exit_code, 2);
  EXPECT_EQ(live(highway() + " --seed 1 --predictor cv --sumo-threads 0 --out " + out).exit_code, 2);
  // Values that are no length at all, each one line naming its option (nan used to run on the default step).
  for (const std::string bad : {"--sumo-step-length nan", "--sumo-step-length inf", "--sumo-step-length 1e308",
                                "--sumo-step-length 0", "--sumo-step-length -0.5", "--action-step-length nan",
                                "--action-step-length 1e308", "--action-step-length 0", "--sumo-threads -2"}) {
    const auto r2 = live(highway() + " --seed 1 --predictor cv " + bad + " --out " + out);
    EXPECT_EQ(r2.exit_code, 2) << bad;
    const std::string flag = bad.substr(0, bad.find(' '));
    EXPECT_NE(r2.err.find(flag), std::string::npos) << bad << ": " << r2.err;
    EXPECT_EQ(newline_count(r2.err), 1) << bad << ": " << r2.err;
    EXPECT_LT(r2.err.size(), 300u) << bad << ": " << r2.err;
  }
  EXPECT_EQ(live(highway() + " --seed 1 --predictor cv --pipeline maybe --out " + out).exit_code, 2);
  EXPECT_EQ(read_file(out + "/summary.json"), "old\n");
}

TEST(LiveCli, PipelinedAndSerialRunsWriteTheSameBytes) {
  TempDir ck, serial, piped;
  const std::string fusion = write_fusion_checkpoint(ck);
  // Fused over cv, every vehicle, plus an ego set so the warnings file has rows to compare.
  const std::string args = highway() + kRun + "--fusion-checkpoint " + fusion + " --egos main_l0.0,main_l0.1 --radius 500 ";
  auto r = live(args + "--pipeline off --out " + serial.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = live(args + "--pipeline on --out " + piped.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"predictions.jsonl.zst", "summary.json", "warnings.csv", "manifest.json"}) {
    EXPECT_EQ(read_file(serial.file(f)), read_file(piped.file(f))) << f << " differs between serial and pipelined";
  }
  EXPECT_GT(prediction_lines(piped.file("predictions.jsonl.zst")).size(), 100u);
  const auto ts = read_json_file(serial.file("timing.json"));
  const auto tp = read_json_file(piped.file("timing.json"));
  EXPECT_EQ(ts["pipeline"], "off");
  EXPECT_EQ(tp["pipeline"], "on");
  for (const auto* t : {&ts, &tp}) {
    EXPECT_EQ((*t)["per_tick"]["rows"].size(), 41u);
    EXPECT_GT((*t)["stages"]["tick_wall"]["total_s"].get<double>(), 0.0);
    EXPECT_GT((*t)["cpu_per_tick"]["sumo_thread"]["mean_ms"].get<double>(), 0.0);
    EXPECT_GT((*t)["cpu_per_tick"]["predict_thread"]["mean_ms"].get<double>(), 0.0);
  }
  EXPECT_EQ(ts["stages"]["wait"]["total_s"].get<double>(), 0.0);  // nothing to wait for on one thread
  // The first tick's SUMO time is its own 5 steps, not the 300 of the 30 s warm-up before it.
  const auto& cols = ts["per_tick"]["columns"];
  const auto col = static_cast<std::size_t>(std::find(cols.begin(), cols.end(), "cpu_sumo_step_ms") - cols.begin());
  ASSERT_LT(col, cols.size());
  const auto& rows = ts["per_tick"]["rows"];
  double others = 0.0;
  for (std::size_t k = 1; k < rows.size(); ++k) others += rows[k][col].get<double>();
  others /= static_cast<double>(rows.size() - 1);
  EXPECT_LT(rows[0][col].get<double>(), 10.0 * others) << "the first tick carries the warm-up";
}

TEST(LiveCli, SumoSteppingOptionsReachSumoAndTheManifest) {
  TempDir out;
  const auto r = live(highway() + kRun + "--predictor cv --sumo-step-length 0.5 --action-step-length 0.5 " +
                      "--sumo-threads 2 --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto opts = manifest(out)["sumo"]["options"].get<std::vector<std::string>>();
  auto value_of = [&](const std::string& key) {
    const auto it = std::find(opts.begin(), opts.end(), key);
    return it == opts.end() || it + 1 == opts.end() ? std::string("(none)") : *(it + 1);
  };
  EXPECT_EQ(value_of("--step-length"), "0.5");
  EXPECT_EQ(value_of("--default.action-step-length"), "0.5");
  EXPECT_EQ(value_of("--threads"), "2");
  EXPECT_EQ(read_json_file(out.file("summary.json"))["ticks"], 41);  // still one tick every 0.5 s
  EXPECT_GT(prediction_lines(out.file("predictions.jsonl.zst")).size(), 0u);
}

TEST(LiveCli, PipelinedPredictorFailureIsExit3OneLineAndNoOutput) {
  TempDir dir;
  // An external baseline that shakes hands, then answers garbage: it fails on
  // the prediction thread, and the failure must reach the main thread.
  const std::string script = dir.file("garbage.py");
  write_file(script,
             "import json, sys\n"
             "for line in sys.stdin:\n"
             "    if json.loads(line).get('type') == 'hello':\n"
             "        print(json.dumps({'protocol': 'trajfuse.external/1'}), flush=True)\n"
             "    else:\n"
             "        print('garbage', flush=True)\n");
  const std::string out = dir.file("out");
  std::filesystem::create_directories(out);
  write_file(out + "/manifest.json", "{\"format\": \"trajfuse.live/1\"}\n");  // an earlier complete run
  for (const char* mode : {"on", "off"}) {
    const auto r = live(highway() + kRun + "--predictor baseline --baseline external --external '/usr/bin/python3 " +
                        script + "' --pipeline " + mode + " --out " + out);
    EXPECT_EQ(r.exit_code, 3) << mode << ": " << r.err;
    EXPECT_EQ(newline_count(r.err), 1) << mode << ": " << r.err;
    EXPECT_NE(r.err.find("garbage"), std::string::npos) << r.err;
    EXPECT_EQ(read_file(out + "/manifest.json"), "{\"format\": \"trajfuse.live/1\"}\n");
    EXPECT_FALSE(std::filesystem::exists(out + "/predictions.jsonl.zst"));
  }
}

TEST(LiveCli, PipelinedSumoErrorMidRunIsExit3OneLineAndNoOutput) {
  TempDir dir;
  // The trip departing at 20 s has no route, while the ticks before it are
  // being predicted on the other thread.
  const UnroutableTrip broken = write_unroutable_trip(dir, 2);
  const std::string out = dir.file("out");
  for (const char* mode : {"on", "off"}) {
    const auto r = live("--net " + broken.net + " --routes " + broken.routes +
                        " --seed 1 --warmup 0 --duration 60 --predictor cv --pipeline " + mode + " --out " + out);
    EXPECT_EQ(r.exit_code, 3) << mode << ": " << r.err;
    EXPECT_EQ(newline_count(r.err), 1) << mode << ": " << r.err;
    EXPECT_NE(r.err.find("vehicle 'lost'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("t=20.000 s"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << mode;
    EXPECT_EQ(staging_left(dir.path().string()), std::vector<std::string>{});
  }
}

// What a killed run left: its exit code, its one stderr line, and the
// simulated time it names ("... at t=12.5 s of the run").
struct KilledRun {
  int exit_code = -1;
  std::string err;
  double t = -1.0;
};

// Starts `trajfuse <command> ... --out <out>` as a real process (no shell),
// waits until its staging folder beside `out` holds SUMO's log (SUMO runs)
// and `delay_s` more, sends `signal` to that process alone (as `kill PID`),
// and waits for it to end.
KilledRun kill_mid_run(const std::vector<std::string>& args, const std::string& out, int signal, double delay_s) {
  const std::filesystem::path parent = std::filesystem::path(out).parent_path();
  std::vector<std::string> argv = {cli_path()};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"--out", out, "--cache-dir", test_cache_dir(), "--quiet"});
  const std::string log = parent.string() + "/killed.log";
  ChildProcess child(argv, log);
  const auto start = std::chrono::steady_clock::now();
  auto waited = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  bool running = false;
  while (!running && !child.poll() && waited() < 120.0) {
    for (const auto& e : std::filesystem::directory_iterator(parent)) {
      if (e.path().filename().string().find(".tmp-") != std::string::npos &&
          std::filesystem::exists(e.path() / "sumo.log")) {
        running = true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  KilledRun k;
  if (!running) {
    ADD_FAILURE() << "the run never started or ended before the signal: " << read_file(log);
    return k;
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
  ::kill(child.pid(), signal);
  const auto sent = waited();
  while (!child.poll()) {
    if (waited() - sent > 60.0) {
      ADD_FAILURE() << "still running 60 s after the signal";
      child.kill_group(SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  k.exit_code = child.exit_code();
  k.err = read_file(log);
  const auto at = k.err.find(" at t=");
  if (at != std::string::npos) k.t = std::stod(k.err.substr(at + 6));
  std::filesystem::remove(log);
  return k;
}

// Every file of a folder, by name, with its bytes.
std::map<std::string, std::string> folder_bytes(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files[e.path().filename().string()] = read_file(e.path().string());
  return files;
}


// An hour of highway traffic (about 100 ticks a second here): the signal
// always lands mid-run, after the first ticks.
const std::vector<std::string> kLongLive = {"live", "--scenario", scenario_file("highway"), "--seed", "4", "--warmup",
                                            "0", "--duration", "3600", "--predictor", "cv"};

TEST(LiveCli, KilledMidRunIsExit3OneLineAndLeavesNoStagingNorOutput) {
  TempDir dir;
  const std::string out = dir.file("out");
  const KilledRun k = kill_mid_run(kLongLive, out, SIGTERM, 1.5);
  EXPECT_EQ(k.exit_code, 3) << k.err;
  EXPECT_EQ(newline_count(k.err), 1) << k.err;
  EXPECT_EQ(k.err.rfind("trajfuse live: runtime failure: interrupted by SIGTERM at t=", 0), 0u) << k.err;
  EXPECT_GE(k.t, 1.0) << "signalled before the first ticks: " << k.err;  // ticks every 0.5 s from t=0.5
  EXPECT_LT(k.t, 3600.0) << k.err;
  EXPECT_NE(k.err.find("; nothing written to " + out + " (an earlier complete run there is kept); rerun: "), std::string::npos) << k.err;
  EXPECT_NE(k.err.find("; rerun: " + cli_path() + " live --scenario "), std::string::npos) << k.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(staging_left(dir.path().string()), std::vector<std::string>{});
}

TEST(LiveCli, InterruptedMidRunKeepsTheEarlierCompleteRunByteForByte) {
  TempDir dir;
  const std::string out = dir.file("out");
  ASSERT_EQ(live(highway() + kRun + "--predictor cv --out " + out).exit_code, 0);
  const auto before = folder_bytes(out);
  ASSERT_TRUE(before.count("manifest.json"));
  for (const bool pipelined : {false, true}) {
    std::vector<std::string> args = kLongLive;
    args.insert(args.end(), {"--pipeline", pipelined ? "on" : "off"});
    const KilledRun k = kill_mid_run(args, out, SIGINT, 1.5);
    EXPECT_EQ(k.exit_code, 3) << k.err;
    EXPECT_EQ(newline_count(k.err), 1) << k.err;
    EXPECT_EQ(k.err.rfind("trajfuse live: runtime failure: interrupted by SIGINT at t=", 0), 0u) << k.err;
    EXPECT_GE(k.t, 1.0) << k.err;
    EXPECT_TRUE(folder_bytes(out) == before) << "the earlier run changed (pipeline " << pipelined << ")";
    EXPECT_EQ(staging_left(dir.path().string()), std::vector<std::string>{});
  }
}

TEST(LiveCli, SimulateKilledMidRunLeavesNoStagingAndKeepsTheEarlierRun) {
  TempDir dir;
  const std::string out = dir.file("out");
  const std::vector<std::string> args = {"simulate", "--scenario", scenario_file("highway"), "--seed", "4",
                                         "--warmup", "0", "--duration", "3600"};
  KilledRun k = kill_mid_run(args, out, SIGTERM, 1.5);
  EXPECT_EQ(k.exit_code, 3) << k.err;
  EXPECT_EQ(newline_count(k.err), 1) << k.err;
  EXPECT_EQ(k.err.rfind("trajfuse simulate: runtime failure: interrupted by SIGTERM at t=", 0), 0u) << k.err;
  EXPECT_NE(k.err.find("; rerun: " + cli_path() + " simulate --scenario "), std::string::npos) << k.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(staging_left(dir.path().string()), std::vector<std::string>{});

  ASSERT_EQ(simulate(highway() + kRun + "--out " + out).exit_code, 0);
  const auto before = folder_bytes(out);
  k = kill_mid_run(args, out, SIGTERM, 1.5);
  EXPECT_EQ(k.exit_code, 3) << k.err;
  EXPECT_EQ(newline_count(k.err), 1) << k.err;
  EXPECT_TRUE(folder_bytes(out) == before) << "the earlier run changed";
  EXPECT_EQ(staging_left(dir.path().string()), std::vector<std::string>{});
}

}  // namespace
}  // namespace trajfuse::sim
