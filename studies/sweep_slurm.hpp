#pragma once
// `trajfuse sweep --emit slurm`: a ready Slurm job array for a sweep, under
// <root>/slurm/:
//   shard.sbatch  one array task per shard: `sweep --shard $SLURM_ARRAY_TASK_ID/N`
//                 into <root>/shard-<I>, resources from the config's `slurm:`
//   merge.sbatch  `merge <root>/shard-0 ... --out <root>/merged`; exits 3
//                 naming the shards that are missing
//   submit.sh     submits the shards that have not finished (all of them the
//                 first time) and the merge after them with
//                 --dependency=afterany, so the merge runs even when a shard
//                 failed; run it again after a failure to finish the sweep
#include <string>

#include "studies/sweep_grid.hpp"

namespace trajfuse::sim {

struct SlurmScripts {
  std::string shard;
  std::string merge;
  std::string submit;
};

// The two commands of the scripts, after the executable: each shard task runs
// `<shard> --shard I/N --jobs J --out <root>/shard-I`, the merge job
// `<merge> <root>/shard-0 ... --out <root>/merged`. The sweep's are
// `sweep --config C` and `merge`; `trajfuse stress` gives its own.
struct SlurmCommands {
  std::string shard;
  std::string merge;
};
SlurmScripts write_slurm_scripts(const SweepConfig& config, const SlurmCommands& commands, const std::string& root,
                                 const std::string& executable);

// `config_path` and `root` are made absolute (the tasks run in another
// folder); `executable` is the trajfuse binary the tasks run.
SlurmScripts write_slurm_scripts(const SweepConfig& config, const std::string& config_path, const std::string& root,
                                 const std::string& executable);

}  // namespace trajfuse::sim
