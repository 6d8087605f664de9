// The generated Slurm scripts, with a stand-in sbatch that records what it is
// asked to submit (the real cluster runs in tests/slurm/test_slurm_sweep.sh).
#include <gtest/gtest.h>

#include <filesystem>

#include "studies/sweep_grid.hpp"
#include "studies/sweep_slurm.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse::sim {
namespace {

using namespace trajfuse::test;

SweepConfig three_shards() {
  return sweep_config_from_yaml(
      "name: s\nscenarios: {highway: highway.yaml}\nseeds: [1]\n"
      "slurm: {shards: 3, cpus_per_task: 2, mem: 3G, time: \"01:30:00\", partition: short, merge_time: \"00:07:00\"}\n",
      "s.yaml", source_dir() + "/scenarios");
}

// A fake sbatch: appends its arguments to calls.txt and prints a job id.
std::string fake_sbatch(const TempDir& tmp) {
  const std::string path = tmp.file("sbatch");
  write_file(path, "#!/bin/bash\necho \"$*\" >> " + tmp.file("calls.txt") + "\necho 4242\n");
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

TEST(SweepSlurmScript, ArrayTaskPerShardWithTheConfigsResources) {
  TempDir tmp;
  const auto s = write_slurm_scripts(three_shards(), tmp.file("c.yaml"), tmp.file("root"), "/opt/bin/trajfuse");
  const std::string shard = read_file(s.shard);
  for (const char* line : {"#SBATCH --array=0-2\n", "#SBATCH --cpus-per-task=2\n", "#SBATCH --mem=3G\n",
                           "#SBATCH --time=01:30:00\n", "#SBATCH --partition=short\n"}) {
    EXPECT_NE(shard.find(line), std::string::npos) << line << " not in\n" << shard;
  }
  EXPECT_NE(shard.find("sweep --config " + tmp.file("c.yaml") + " --shard \"$I/3\""), std::string::npos) << shard;
  EXPECT_NE(shard.find("--out " + tmp.file("root") + "/shard-\"$I\""), std::string::npos) << shard;
  const std::string merge = read_file(s.merge);
  EXPECT_NE(merge.find("merge " + tmp.file("root") + "/shard-0 " + tmp.file("root") + "/shard-1 " + tmp.file("root") +
                       "/shard-2 --out " + tmp.file("root") + "/merged"),
            std::string::npos)
      << merge;
  EXPECT_NE(merge.find("#SBATCH --time=00:07:00\n"), std::string::npos) << merge;
}

TEST(SweepSlurmScript, SubmitSendsUnfinishedShardsThenTheMergeAfterAny) {
  TempDir tmp;
  const auto s = write_slurm_scripts(three_shards(), tmp.file("c.yaml"), tmp.file("root"), "/opt/bin/trajfuse");
  const std::string sbatch = fake_sbatch(tmp);

  auto r = run_command("SBATCH=" + sbatch + " bash " + s.submit);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(tmp.file("calls.txt")), "--parsable --array=0,1,2 " + s.shard + "\n--parsable --dependency=afterany:4242 " +
                                                  s.merge + "\n");

  // Shard 1 finished, shard 0 finished with a failed job, shard 2 not at all.
  for (const char* i : {"0", "1"}) std::filesystem::create_directories(tmp.file("root/shard-" + std::string(i)));
  write_file(tmp.file("root/shard-0/sweep.json"), "{\n  \"all_ok\": false\n}\n");
  write_file(tmp.file("root/shard-1/sweep.json"), "{\n  \"all_ok\": true\n}\n");
  std::filesystem::remove(tmp.file("calls.txt"));
  r = run_command("SBATCH=" + sbatch + " bash " + s.submit);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(tmp.file("calls.txt")), "--parsable --array=0,2 " + s.shard + "\n--parsable --dependency=afterany:4242 " +
                                                  s.merge + "\n");

  // Everything finished: only the merge.
  write_file(tmp.file("root/shard-0/sweep.json"), "{\n  \"all_ok\": true\n}\n");
  std::filesystem::create_directories(tmp.file("root/shard-2"));
  write_file(tmp.file("root/shard-2/sweep.json"), "{\n  \"all_ok\": true\n}\n");
  std::filesystem::remove(tmp.file("calls.txt"));
  r = run_command("SBATCH=" + sbatch + " bash " + s.submit);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(tmp.file("calls.txt")), "--parsable " + s.merge + "\n");
}

}  // namespace
}  // namespace trajfuse::sim
