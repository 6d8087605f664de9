// `trajfuse run` for real on a tiny study: every file of the report, sample
// counts that match the simulations' own manifests, resume after a kill
// giving byte-identical results, a finished run left alone, a foreign
// folder refused, a failing step named with its rerun command.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "predictor/errors.hpp"
#include "studies/study_config.hpp"
#include "studies/study_pipeline.hpp"
#include "tests/studies/run_test_support.hpp"

namespace trajfuse::sim {
namespace {

namespace fs = std::filesystem;
using namespace trajfuse::sim::test;

std::size_t count_lines(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += line.empty() ? 0 : 1;
  return n;
}

std::int64_t manifest_samples(const fs::path& sim_jobs, const std::string& family, int seed) {
  const auto m = read_json_file((sim_jobs / family / ("seed-" + std::to_string(seed)) / "manifest.json").string());
  return m["counts"]["samples"].get<std::int64_t>();
}

TEST(StudyConfig, ShippedFileEqualsTheBuiltInDefaults) {
  const StudyConfig file = load_study_config(source_dir() + "/configs/run.yaml");
  EXPECT_EQ(study_config_json(file), study_config_json(StudyConfig{}));
}

TEST(StudyConfig, UnknownKeysAndSharedSeedsAreErrorsNamingTheKey) {
  try {
    study_config_from_yaml("families: [highway]\nduraton: 3\n", "r.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("duraton"), std::string::npos) << e.what();
  }
  try {
    study_config_from_yaml("seeds: {train: [1, 2], heldout: [2], eval: [3]}\n", "r.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("disjoint"), std::string::npos) << e.what();
  }
  EXPECT_THROW(study_config_from_yaml("quick: {duration: -1}\n", "r.yaml"), InputError);
}

TEST(StudyConfig, QuickVariantShrinksOnlyTheSizes) {
  const StudyConfig c;
  const StudyConfig q = c.quick_variant();
  EXPECT_EQ(q.duration, c.quick.duration);
  EXPECT_EQ(q.baseline_epochs, c.quick.baseline_epochs);
  EXPECT_EQ(q.closed_loop.seed_to, c.closed_loop.seed_from + c.quick.closed_loop_seeds - 1);
  EXPECT_EQ(q.families, c.families);
  EXPECT_EQ(q.seeds.eval, c.seeds.eval);
}

struct TinyRun {
  TempDir dir;
  std::string config = dir.file("run.yaml");
  std::string baseline_config = dir.file("context_net.yaml");
  TinyRun() {
    write_file(baseline_config, read_file(source_dir() + "/configs/context_net.yaml"));
    write_file(config, tiny_study_yaml("highway, urban_grid", 0, baseline_config));
  }
  CommandResult run(const std::string& out) const { return run_with_cache("run --config " + config + " --out " + out); }
};

TEST(RunCli, TinyStudyWritesTheReportAndResumesByteIdentically) {
  TinyRun tiny;
  const std::string a = tiny.dir.file("a");
  const auto r = tiny.run(a);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"report.md", "report.html", "study_metrics.json", "manifest.json", "timing.json",
                        "plan.json", "models/context_net.json", "models/fusion.json", "predictions/fused_eval.jsonl",
                        "evaluation/fused/metrics.json", "evaluation/baselines/metrics.json"}) {
    EXPECT_TRUE(fs::exists(fs::path(a) / f)) << f;
  }
  // The splits hold exactly the samples the simulations report, by seed.
  const fs::path jobs = fs::path(a) / "sim" / "jobs";
  const std::int64_t eval_n = manifest_samples(jobs, "highway", 3) + manifest_samples(jobs, "urban_grid", 3);
  EXPECT_EQ(static_cast<std::int64_t>(count_lines(a + "/data/eval.jsonl")), eval_n);
  EXPECT_EQ(static_cast<std::int64_t>(count_lines(a + "/data/train.jsonl")),
            manifest_samples(jobs, "highway", 1) + manifest_samples(jobs, "urban_grid", 1));
  EXPECT_EQ(count_lines(a + "/data/train_heldout.jsonl"),
            count_lines(a + "/data/train.jsonl") + count_lines(a + "/data/heldout.jsonl"));
  const std::string md = read_file(a + "/report.md");
  EXPECT_NE(md.find("| all | " + std::to_string(eval_n) + " |"), std::string::npos) << md;
  EXPECT_NE(md.find("trajfuse train-baseline"), std::string::npos);
  EXPECT_NE(md.find("evaluation/fused/figures/"), std::string::npos);
  const auto metrics = read_json_file(a + "/study_metrics.json")["metrics"];
  const auto eval = read_json_file(a + "/evaluation/fused/metrics.json");
  EXPECT_EQ(metrics["ade.all.fused"].get<double>(), eval["groups"]["all"]["table1"]["fused"]["ade"].get<double>());
  EXPECT_TRUE(metrics.contains("ade.all.cv"));
  EXPECT_EQ(read_json_file(a + "/manifest.json")["format"], kStudyManifestFormat);

  // A finished run is left alone.
  const auto before = fs::last_write_time(a + "/report.md");
  const auto again = tiny.run(a);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("nothing to do"), std::string::npos) << again.err;
  EXPECT_EQ(fs::last_write_time(a + "/report.md"), before);

  // Killed once the baseline is trained, then resumed: the same bytes.
  const std::string b = tiny.dir.file("b");
  const std::string pid_file = tiny.dir.file("b.pid");
  // Grouped: run_command appends its own redirections, which must not replace the pid file's.
  run_command("(TRAJFUSE_CACHE_DIR=" + test_cache_dir() + " setsid " + cli_path() + " run --quiet --config " +
              tiny.config + " --out " + b + " > /dev/null 2>&1 & echo $! > " + pid_file + ")");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  while (!fs::exists(b + "/models/context_net.json") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const int pid = std::stoi(read_file(pid_file));
  ::kill(-pid, SIGKILL);  // the whole session: the run and its current step
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_FALSE(fs::exists(b + "/manifest.json"));
  const auto resumed = tiny.run(b);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("train-baseline: done earlier"), std::string::npos) << resumed.err;
  for (const char* f : {"study_metrics.json", "report.md", "models/context_net.json", "models/fusion.json",
                        "predictions/fused_eval.jsonl", "data/train.jsonl", "evaluation/fused/metrics.json"}) {
    // Checkpoints, metrics and the report name their input files: the two
    // runs differ in their folder only, so that is the one substitution made.
    std::string fa = read_file(a + "/" + f), fb = read_file(b + "/" + f);
    for (std::size_t at = fb.find(b); at != std::string::npos; at = fb.find(b, at + a.size())) fb.replace(at, b.size(), a);
    if (std::string(f) == "models/context_net.json") {
      // Its checksum covers the provenance paths: compare everything else, weights included.
      auto ja = nlohmann::json::parse(fa), jb = nlohmann::json::parse(fb);
      ja.erase("checksum");
      jb.erase("checksum");
      fa = ja.dump();
      fb = jb.dump();
    }
    EXPECT_TRUE(fa == fb) << f << " differs between the uninterrupted and the resumed run";
  }
}

TEST(RunCli, AnotherConfigIntoTheSameFolderIsRefused) {
  TinyRun tiny;
  const std::string out = tiny.dir.file("o");
  fs::create_directories(out);
  write_file(out + "/plan.json", R"({"format":"trajfuse.run-plan/1","config_hash":"fnv1a64:0"})");
  const auto r = tiny.run(out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("another config"), std::string::npos) << r.err;
}

TEST(RunCli, AFailingStepIsNamedWithItsRerunCommand) {
  TinyRun tiny;
  write_file(tiny.baseline_config, "training: {epochz: 3}\n");  // the child train-baseline rejects it (exit 2)
  const std::string out = tiny.dir.file("f");
  const auto r = tiny.run(out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("step 'train-baseline' failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rerun: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("epochz"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/manifest.json"));
  EXPECT_TRUE(fs::exists(out + "/data/train.jsonl"));  // the simulations are kept for the rerun
}

TEST(RunCli, MissingConfigIsExitTwo) {
  TempDir dir;
  const auto r = run_cli("run --config " + dir.file("nope.yaml") + " --out " + dir.file("o"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nope.yaml"), std::string::npos) << r.err;
}

TEST(StudyConfig, HostileValuesNameFileLineAndKey) {
  auto error = [](const std::string& yaml) {
    try {
      study_config_from_yaml(yaml, "r.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("families: [highway]\nclosed_loop:\n  seeds:\n    form: 1\n"), "r.yaml:4: unknown key 'closed_loop.seeds.form'");
  EXPECT_EQ(error("families: [highway]\nquick:\n  duration: -1\n"), "r.yaml:3: key 'quick.duration' must be positive");
  EXPECT_EQ(error("families: [highway]\n\njobs: 0\n"), "r.yaml:3: key 'jobs' must be at least 1");
  EXPECT_EQ(error("format: trajfuse.run/0\n"), "r.yaml:1: key 'format' is 'trajfuse.run/0', expected '" +
                                                   std::string(kStudyConfigFormat) + "'");
}

}  // namespace
}  // namespace trajfuse::sim
