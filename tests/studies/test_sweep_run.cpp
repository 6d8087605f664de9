// Sweeps end to end: real `trajfuse sweep` and `trajfuse merge` processes,
// each job a real short SUMO run.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "tests/studies/test_sweep_support.hpp"

extern char** environ;

namespace trajfuse::sim::test {
namespace {

namespace fs = std::filesystem;

// 4 jobs of 8 s recorded after a 4 s warm-up: a few seconds each.
const char* kSmallGrid =
    "parameters: {traffic.demand: [1500, 2500]}\n"
    "seeds: [1, 2]\n"
    "args: [--duration, \"8\", --warmup, \"4\"]\n"
    "job: {timeout: 300, retries: 0}\n"
    "summary: {samples: counts.samples, accel: counts.regimes.counts.accel, vehicles: counts.vehicles,"
    " collisions: events.collisions, missing: counts.no_such_field}\n";

// Starts `trajfuse sweep` as a child of the test, so that it can be killed.
pid_t start_sweep(const std::string& config, const std::string& out, const std::string& log) {
  std::vector<std::string> argv = {cli_path(), "sweep", "--config", config, "--out", out, "--jobs", "1"};
  std::vector<std::string> env = {"TRAJFUSE_CACHE_DIR=" + test_cache_dir()};
  for (char** e = environ; *e; ++e) env.emplace_back(*e);
  std::vector<char*> a, en;
  for (auto& s : argv) a.push_back(s.data());
  a.push_back(nullptr);
  for (auto& s : env) en.push_back(s.data());
  en.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, a[0], &fa, nullptr, a.data(), en.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start trajfuse sweep");
  return pid;
}

TEST(SweepRun, KilledSweepResumesToTheBytesOfAnUninterruptedOne) {
  TempDir tmp;
  const std::string config = write_sweep_config(tmp, "resume", kSmallGrid);
  const fs::path out = tmp.path() / "out", reference = tmp.path() / "reference";

  const auto whole = sweep_cli("sweep --config " + config + " --out " + out.string() + " --jobs 2");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  fs::rename(out, reference);

  // Same folder name, so that paths inside manifests and rerun commands agree.
  const pid_t pid = start_sweep(config, out.string(), tmp.file("killed.log"));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  while (count_manifests(out) < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep ended before it was killed: " << read_file(tmp.file("killed.log"));
  const std::size_t done_before = count_manifests(out);
  ASSERT_GE(done_before, 1u);
  ASSERT_LT(done_before, 4u) << "all jobs finished before the kill: nothing to resume";
  EXPECT_FALSE(fs::exists(out / "sweep.json"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));

  const auto resumed = sweep_cli("sweep --config " + config + " --out " + out.string() + " --jobs 2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("(" + std::to_string(done_before) + " already done, " + std::to_string(4 - done_before) +
                             " run)"),
            std::string::npos)
      << resumed.err;

  const auto got = tree_files(out), want = tree_files(reference);
  for (const auto& [path, bytes] : got) EXPECT_TRUE(want.count(path)) << path << " is left over from the killed sweep";
  for (const auto& [path, bytes] : want) {
    ASSERT_TRUE(got.count(path)) << path << " missing after the resume";
    EXPECT_TRUE(got.at(path) == bytes) << path << " differs from the uninterrupted sweep";
  }

  // The summary's numbers are those of the jobs' own files.
  const auto summary = read_json_file((out / "summary.json").string());
  ASSERT_EQ(summary["jobs"].size(), 4u);
  for (const auto& job : summary["jobs"]) {
    const fs::path dir = out / "jobs" / job["id"].get<std::string>();
    EXPECT_EQ(job["values"]["samples"].get<double>(), static_cast<double>(count_lines((dir / "samples.jsonl").string())));
    EXPECT_TRUE(job["values"]["missing"].is_null());
  }
}

TEST(SweepRun, MergedShardsGiveTheSingleMachineSummary) {
  TempDir tmp;
  const std::string config = write_sweep_config(tmp, "shards", kSmallGrid);
  const std::string single = tmp.file("single");
  const auto whole = sweep_cli("sweep --config " + config + " --out " + single + " --jobs 2");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;

  std::string dirs;
  std::size_t jobs_in_shards = 0;
  for (int i = 0; i < 3; ++i) {
    const std::string d = tmp.file("shard-" + std::to_string(i));
    const auto r = sweep_cli("sweep --config " + config + " --out " + d + " --jobs 2 --shard " + std::to_string(i) + "/3");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    jobs_in_shards += read_json_file(d + "/sweep.json")["jobs"].size();
    dirs += " " + d;
  }
  EXPECT_EQ(jobs_in_shards, 4u);
  const auto merged = sweep_cli("merge" + dirs + " --out " + tmp.file("merged"));
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  for (const char* f : {"summary.json", "summary.md", "summary.csv"}) {
    EXPECT_TRUE(read_file(tmp.file(std::string("merged/") + f)) == read_file(single + "/" + f)) << f;
  }

  // A shard left out is named, and nothing is written.
  const auto partial = sweep_cli("merge " + tmp.file("shard-0") + " " + tmp.file("shard-2") + " --out " +
                                 tmp.file("partial"));
  EXPECT_EQ(partial.exit_code, 3);
  EXPECT_NE(partial.err.find("missing shards 1 of 3"), std::string::npos) << partial.err;
  EXPECT_FALSE(fs::exists(tmp.file("partial/summary.json")));
}

TEST(SweepRun, FailingAndHangingJobsAreIsolatedAndNamedWithTheirRerunCommand) {
  TempDir tmp;
  // Seed 1 is an ordinary job; seed 2 asks for a road without lanes (bad input,
  // exit 2, not retried); seed 3 would simulate for a day and is killed at the
  // timeout, then retried once.
  const std::string config = write_sweep_config(tmp, "faults",
                                                "parameters: {duration: [10]}\nseeds: [1]\n"
                                                "include: [{scenario: highway, seed: 2, duration: 10, road.lanes: 0},"
                                                " {scenario: highway, seed: 3, duration: 86400}]\n"
                                                "args: [--warmup, \"2\"]\n"
                                                "job: {timeout: 8, retries: 1}\n"
                                                "summary: {samples: counts.samples}\n");
  const std::string out = tmp.file("out");
  // Compile the network beforehand, so that the ordinary job's time is its run alone.
  ASSERT_EQ(sweep_cli("simulate --scenario " + scenario_file("highway") + " --seed 1 --warmup 0 --duration 1 --out " +
                      tmp.file("warm")).exit_code,
            0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = sweep_cli("sweep --config " + config + " --out " + out + " --jobs 2");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_LT(wall, 60.0);

  const auto summary = read_json_file(out + "/summary.json");
  ASSERT_EQ(summary["jobs"].size(), 3u);
  std::map<std::string, nlohmann::json> by_id;
  for (const auto& j : summary["jobs"]) by_id[j["id"].get<std::string>()] = j;
  EXPECT_EQ(by_id["highway/duration=10/seed-1"]["status"], "ok");
  EXPECT_GT(by_id["highway/duration=10/seed-1"]["values"]["samples"].get<double>(), 0.0);
  EXPECT_EQ(by_id["highway/duration=10/road.lanes=0/seed-2"]["status"], "failed");
  EXPECT_EQ(by_id["highway/duration=10/road.lanes=0/seed-2"]["exit_code"], 2);
  EXPECT_EQ(by_id["highway/duration=86400/seed-3"]["status"], "timeout");
  EXPECT_EQ(summary["counts"]["failed"], 2);

  // Attempts: exit 2 is not retried, the timeout is.
  const auto timing = read_json_file(out + "/timing.json");
  for (const auto& j : timing["jobs"]) {
    const std::string id = j["id"].get<std::string>();
    const int expected = id == "highway/duration=86400/seed-3" ? 2 : 1;
    EXPECT_EQ(j["attempts"].get<int>(), expected) << id;
  }

  // Each failure is named with a command that reruns it.
  for (const std::string id : {"highway/duration=10/road.lanes=0/seed-2", "highway/duration=86400/seed-3"}) {
    EXPECT_NE(r.err.find("failed job " + id), std::string::npos) << r.err;
  }
  const std::string marker = "rerun: ";
  const auto at = r.err.find(marker, r.err.find("failed job highway/duration=10/road.lanes=0/seed-2"));
  ASSERT_NE(at, std::string::npos) << r.err;
  const std::string rerun = r.err.substr(at + marker.size(), r.err.find('\n', at) - at - marker.size());
  const auto again = run_command(rerun);
  EXPECT_EQ(again.exit_code, 2) << rerun;
  EXPECT_NE(again.err.find("road.lanes"), std::string::npos) << again.err;

  // No process of the killed job is left running.
  for (const auto& e : fs::directory_iterator("/proc")) {
    std::string cmdline;
    try {
      cmdline = read_file((e.path() / "cmdline").string());
    } catch (const std::exception&) {
      continue;
    }
    EXPECT_EQ(cmdline.find("duration=86400"), std::string::npos) << "still running: pid " << e.path().filename();
  }
}

TEST(SweepRun, FolderOfAnotherSweepIsRefused) {
  TempDir tmp;
  const std::string a = write_sweep_config(tmp, "a", "seeds: [1]\nargs: [--warmup, \"2\", --duration, \"2\"]\n");
  const std::string b = write_sweep_config(tmp, "b", "seeds: [2]\n");
  const std::string out = tmp.file("out");
  ASSERT_EQ(sweep_cli("sweep --config " + a + " --out " + out).exit_code, 0);
  const auto r = sweep_cli("sweep --config " + b + " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds another sweep"), std::string::npos) << r.err;
  const auto shard = sweep_cli("sweep --config " + a + " --out " + out + " --shard 0/2");
  EXPECT_EQ(shard.exit_code, 2) << shard.err;
}

}  // namespace
}  // namespace trajfuse::sim::test
