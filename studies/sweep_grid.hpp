#pragma once
// A sweep's definition (configs/sweeps/*.yaml, docs/sweeps.md) and its grid:
// scenarios x parameters x seeds x predictor variants, minus `exclude`, plus
// `include`. Every job is one `trajfuse` subcommand run with its own output
// folder; its id is a stable string built from its grid values only, so
// neither the order of the config nor of the expansion moves a job.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/shell_quote.hpp"  // rerun commands and scripts quote with it (sweep_slurm, apps)
#include "predictor/config_keys.hpp"

namespace trajfuse::sim {

inline constexpr const char* kSweepConfigFormat = "trajfuse.sweep-config/1";
// Most jobs one sweep may expand to (grid and include together); a config
// beyond it is exit 2 before anything is allocated (docs/sweeps.md, "Limits").
inline constexpr std::int64_t kMaxSweepJobs = 100000;

// Per-job policy. A job whose attempt exits 2 (bad input) is not retried: the
// same input fails again.
struct SweepJobPolicy {
  double timeout = 1800.0;  // s per attempt; the job's process group is then killed
  int retries = 1;          // further attempts after a runtime failure or timeout
};

// Resources of one Slurm array task (sweep --emit slurm, docs/sweeps.md).
struct SweepSlurm {
  int shards = 4;             // array tasks; each runs `sweep --shard I/shards`
  int cpus_per_task = 2;      // also the --jobs of each task
  std::string mem = "4G";     // per task (sbatch --mem)
  std::string time = "02:00:00";
  std::string partition;      // "" = the cluster's default
  std::string account;        // "" = none
  std::string merge_mem = "1G";         // the dependent merge job
  std::string merge_time = "00:15:00";
};

// A field of the summary: `label` read from `file` (a JSON file in the job's
// folder) at the dotted `path`. A number is taken as is, true/false as 1/0, a
// list or mapping as its number of entries.
struct SweepField {
  std::string label;
  std::string file = "manifest.json";
  std::string path;
};

using Assignment = std::vector<std::pair<std::string, std::string>>;  // key -> YAML scalar text

struct SweepConfig {
  std::string name;
  std::string command = "simulate";  // simulate | closed-loop
  std::vector<std::pair<std::string, std::string>> scenarios;              // name -> file (absolute)
  std::vector<std::pair<std::string, std::vector<std::string>>> parameters;  // scenario key -> values
  std::vector<std::int64_t> seeds;
  std::vector<std::string> variants;  // closed-loop predictor variants
  std::vector<Assignment> include;
  std::vector<Assignment> exclude;
  std::vector<std::string> args;  // extra arguments of every job
  // Extra arguments of the jobs of one variant (set by `trajfuse stress`: the
  // checkpoints only the variants that use them may be given).
  std::vector<std::pair<std::string, std::vector<std::string>>> variant_args;
  SweepJobPolicy job;
  std::vector<SweepField> summary;
  SweepSlurm slurm;

  std::string file;  // where it was read from
  std::string text;  // its bytes, for the sweep's identity
};

struct SweepJob {
  std::string id;        // e.g. "highway/traffic.demand=3000/seed-3/cv"
  std::string scenario;  // grid name
  std::string scenario_file;
  Assignment params;     // sorted by key
  std::int64_t seed = 0;
  std::string variant;   // "" unless the command takes a predictor
};

// Reads a sweep config strictly (unknown keys name file:line and key path).
// Relative scenario paths are resolved against the config's folder.
SweepConfig load_sweep_config(const std::string& path);
SweepConfig sweep_config_from_yaml(const std::string& text, const std::string& name, const std::string& base_dir);

// Pieces of the reader that `trajfuse stress` shares (studies/stress_config.hpp):
// a name (letters, digits, _ - .); a seed list or "FIRST..LAST" at `key`
// (required, no repeats); the `job:` and `slurm:` sections.
bool is_sweep_name(const std::string& s);
std::vector<std::int64_t> read_seed_list(YamlMap& map, const std::string& key);
// The same as table entries: `seed_list_of` reads a seed list at its key;
// the `job:` and `slurm:` sections are declared under `section`.
ConfigKeys::CustomRead seed_list_of(std::vector<std::int64_t>& seeds);
void declare_job_policy(ConfigKeys& keys, const std::string& section, SweepJobPolicy& policy);
void declare_slurm(ConfigKeys& keys, const std::string& section, SweepSlurm& slurm);

// The jobs of the sweep, sorted by id. Throws InputError for two jobs with the
// same id or an include/exclude entry naming an unknown axis or value.
std::vector<SweepJob> expand_grid(const SweepConfig& config);

// The argument vector of a job after the executable: the subcommand, its
// options, `--out out_dir`.
std::vector<std::string> job_arguments(const SweepConfig& config, const SweepJob& job, const std::string& out_dir);

// The folder of a job under a sweep's output: <out>/jobs/<id>.
std::string job_dir(const std::string& sweep_out, const SweepJob& job);

}  // namespace trajfuse::sim
