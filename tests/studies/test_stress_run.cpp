// `trajfuse stress` end to end on a tiny config (real libsumo child runs,
// a few seconds): the outputs, their determinism on a rerun that keeps every
// run, and the Slurm scripts.
#include <gtest/gtest.h>

#include <filesystem>

#include "predictor/json_io.hpp"
#include "tests/studies/test_sweep_support.hpp"

namespace trajfuse::sim {
namespace {

using test::TempDir;

// One family, two levels, one seed, two variants that need no checkpoints: 4 runs of 10 s.
std::string tiny_config(const TempDir& dir) {
  const std::string path = dir.file("tiny.yaml");
  test::write_file(path, "name: tiny\nseeds: [3]\nvariants: [none, cv]\nduration: 10\n"
                         "families:\n  lead_brake:\n    scenario: " + test::scenario_file("conflict_highway_brake") +
                         "\n    parameter: stressors.ego_events.0.brake_decel\n    range: [0, 9]\n    levels: [2, 9]\n"
                         "bootstrap: {resamples: 50}\nslurm: {shards: 2, cpus_per_task: 1}\n");
  return path;
}

TEST(StressRun, TinyStudyWritesItsReportAndARerunKeepsEveryRunAndEveryByte) {
  TempDir dir;
  const std::string cfg = tiny_config(dir);
  const std::string out = dir.file("out");
  const auto r = test::sweep_cli("stress --config " + cfg + " --out " + out + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = read_json_file(out + "/stress.json");
  EXPECT_EQ(j.at("format"), "trajfuse.stress/1");
  ASSERT_EQ(j.at("families").size(), 1u);
  const auto& fam = j["families"][0];
  EXPECT_EQ(fam.at("parameter"), "stressors.ego_events.0.brake_decel");
  ASSERT_EQ(fam.at("levels").size(), 2u);
  for (const auto& level : fam["levels"]) {
    for (const char* v : {"none", "cv"}) {
      const auto& x = level.at("variants").at(v);
      EXPECT_EQ(x.at("runs"), 1);
      // The rate is collided_runs / runs, and the Wilson interval holds it.
      const double rate = x.at("collision_rate").get<double>();
      EXPECT_EQ(rate, x.at("collided_runs").get<double>());
      EXPECT_LE(x.at("collision_rate_low").get<double>(), rate);
      EXPECT_GE(x.at("collision_rate_high").get<double>(), rate);
    }
  }
  EXPECT_TRUE(fam.at("critical_difficulty").contains("cv"));
  EXPECT_TRUE(std::filesystem::exists(out + "/figures/stress_lead_brake.svg"));
  EXPECT_TRUE(std::filesystem::exists(out + "/stress.html"));
  EXPECT_EQ(read_json_file(out + "/manifest.json").at("format"), "trajfuse.stress-study/1");
  // Each run's cost is in its own timing.json.
  EXPECT_TRUE(std::filesystem::exists(out + "/jobs/lead_brake/stressors.ego_events.0.brake_decel=9/seed-3/cv/timing.json"));

  const auto before = test::tree_files(out);
  const auto again = test::sweep_cli("stress --config " + cfg + " --out " + out + " --jobs 2");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("4 kept, 0 run now"), std::string::npos) << again.out;
  EXPECT_EQ(test::tree_files(out), before);
}

TEST(StressRun, EmitSlurmWritesShardTasksOfTheStressCommandAndAMergeOfTheirFolders) {
  TempDir dir;
  const std::string cfg = tiny_config(dir);
  const auto r = test::sweep_cli("stress --config " + cfg + " --out " + dir.file("cluster") + " --emit slurm");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string shard = test::read_file(dir.file("cluster/slurm/shard.sbatch"));
  EXPECT_NE(shard.find(" stress --config " + cfg + " --shard \"$I/2\""), std::string::npos) << shard;
  const std::string merge = test::read_file(dir.file("cluster/slurm/merge.sbatch"));
  EXPECT_NE(merge.find(" stress --config " + cfg + " --merge " + dir.file("cluster") + "/shard-0 " + dir.file("cluster") +
                       "/shard-1 --out " + dir.file("cluster") + "/merged"),
            std::string::npos)
      << merge;
}

}  // namespace
}  // namespace trajfuse::sim
