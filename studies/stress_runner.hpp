#pragma once
// `trajfuse stress` (docs/stress.md): trains baseline and fusion on the
// families' own traffic (training seeds, disjoint from the stress seeds) as
// child `simulate` / `train-baseline` / `predict` / `train-fusion` runs, or
// takes named checkpoints; then runs every family x level x seed x variant as
// an ordinary `closed-loop` child run through the sweep runner (parallel,
// resumable, per-run timeout, shards, Slurm), and aggregates the finished
// runs into stress.json, stress.md, stress.html and one figure per family.
// Output folder:
//   training/          sim/ (a simulate sweep), data/, models/, logs/   (when trained)
//   plan.json, jobs/<family>/<key>=<level>/seed-<n>/<variant>/, sweep.json, summary.*   (the sweep)
//   stress.json, stress.md, stress.html, figures/stress_<family>.svg
//   manifest.json      written last (trajfuse.stress-study/1)
//   timing.json        wall times: the only file that differs between identical runs
#include <ostream>
#include <string>
#include <vector>

#include "studies/stress_config.hpp"
#include "studies/stress_stats.hpp"
#include "studies/sweep_shard.hpp"

namespace trajfuse::sim {

inline constexpr const char* kStressFormat = "trajfuse.stress/1";
inline constexpr const char* kStressManifestFormat = "trajfuse.stress-study/1";

struct StressOptions {
  std::string out_dir;
  std::string executable;  // the trajfuse binary every child runs
  int jobs = 1;
  Shard shard;
  bool progress_bar = false;
  std::ostream* log = nullptr;  // one line per phase; none when null
  // Shard folders to aggregate instead of running (the Slurm merge job,
  // `stress --merge DIR...`): every run must be complete in one of them.
  std::vector<std::string> merge_from;
};

// One family x level x variant over the seeds.
struct StressCell {
  std::string level;
  double value = 0.0;
  std::string variant;
  int runs = 0, collided_runs = 0;
  std::int64_t collisions = 0;  // ego collision pairs, summed
  RateInterval rate;            // collided_runs / runs, Wilson
  double distance_m = 0.0;
  std::int64_t hard_brakes = 0;
  double warning_recall = 0.0, warning_precision = 0.0;  // NaN when undefined
  double event_recall = 0.0;
  double median_lead_time = 0.0;  // NaN without caught events
  std::optional<double> min_ttc;
  std::vector<int> collided;  // per seed, the config's seed order
};

struct StressPair {
  std::string variant, reference;
  std::optional<PairedCritical> critical;  // variant - reference, level positions
  std::string verdict;
};

struct StressFamilyResult {
  StressFamily family;
  std::vector<StressCell> cells;  // level-major, then the config's variant order
  std::vector<std::pair<std::string, CriticalDifficulty>> critical;  // per variant
  std::vector<StressPair> pairs;
};

struct StressResult {
  std::vector<StressFamilyResult> families;
  std::vector<std::string> variants;
  std::vector<std::int64_t> seeds;
  double confidence = 0.95;
};

// Aggregates the finished runs under the sweep folders `sweep_outs` (one, or
// the shards). Throws RuntimeFailure naming the first run that is missing.
StressResult aggregate_stress(const StressConfig& c, const std::vector<std::string>& sweep_outs);

// Runs (or resumes) the study; on a shard only that shard's runs (the
// aggregation needs them all: run without --shard, or again on one machine,
// to write stress.json). Returns the stdout summary.
std::string run_stress(const StressConfig& c, const StressOptions& options);

}  // namespace trajfuse::sim
