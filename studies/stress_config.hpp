#pragma once
// A stress study's definition (configs/stress.yaml, docs/stress.md): conflict
// families, each a scenario file with one difficulty key (a scenario key path,
// run as `closed-loop --set key=value`), its admissible range and its levels
// from easy to hard; seeds; predictor variants; the checkpoints of baseline
// and fused, named or trained by the command on seeds disjoint from the
// stress seeds; the quick subset; job policy and Slurm resources as `sweep`.
// Everything is checked when read (exit 2 naming file, line and key), before
// anything runs: levels outside the range or not accepted by the scenario's
// strict reader, unknown families or levels in `quick`, missing checkpoints.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "studies/sweep_grid.hpp"

namespace trajfuse::sim {

inline constexpr const char* kStressConfigFormat = "trajfuse.stress-config/1";

struct StressFamily {
  std::string name;           // letters, digits, _ - . (the job ids' first part)
  std::string scenario_file;  // absolute
  std::string description;
  std::string parameter;      // scenario key path, e.g. stressors.ego_events.0.brake_decel
  std::string label;          // axis label, e.g. "lead braking deceleration (m/s^2)"
  double range_lo = 0.0, range_hi = 0.0;
  std::vector<std::string> levels;   // as written (the --set value and id), easy to hard
  std::vector<double> level_values;  // the same as numbers, strictly monotone
  std::vector<std::string> quick_levels;  // a subset of levels, in their order; empty = all
};

// Training of baseline and fusion by the command (docs/stress.md): every
// family's scenario at its default keys simulated with `seeds` (training)
// and `heldout_seeds` (epoch and checkpoint choice) for `duration` s.
struct StressTraining {
  std::vector<std::int64_t> seeds, heldout_seeds;
  double duration = 60.0;
  int baseline_epochs = 0, fusion_epochs = 0;  // 0 = configs/context_net.yaml's, configs/fusion.yaml's
};

struct StressQuick {
  std::vector<std::int64_t> seeds;
  std::vector<std::string> variants;   // empty = the study's
  std::vector<std::string> families;   // empty = all
  std::optional<StressTraining> training;  // empty = the study's
};

struct StressConfig {
  std::string name;
  std::vector<StressFamily> families;
  std::vector<std::int64_t> seeds;
  std::vector<std::string> variants;
  double duration = 25.0;     // s recorded per run (closed-loop --duration)
  int oracle_iterations = 10; // closed-loop --oracle-iterations
  std::string baseline_checkpoint, fusion_checkpoint;  // absolute; "" = trained (training)
  std::optional<StressTraining> training;
  std::optional<StressQuick> quick;
  int bootstrap_resamples = 1000;
  std::uint64_t bootstrap_seed = 20;
  double confidence = 0.95;
  SweepJobPolicy job;
  SweepSlurm slurm;

  std::string file;  // where it was read from
  std::string text;  // its bytes, for the study's identity
};

StressConfig load_stress_config(const std::string& path);
StressConfig stress_config_from_yaml(const std::string& text, const std::string& name, const std::string& base_dir);

// The config as `--quick` runs it: quick seeds, variants, families, levels and training.
StressConfig quick_view(const StressConfig& c);

// True when a variant needs the baseline checkpoint (baseline, fused).
bool stress_needs_checkpoints(const StressConfig& c);

// The closed-loop sweep of the study: one job per family x level x seed x
// variant (ids <family>/<key>=<level>/seed-<n>/<variant>), each
// `closed-loop --set key=level --duration D`, baseline and fused given their
// checkpoints. `identity` is hashed into the sweep's plan (config bytes, quick).
SweepConfig stress_sweep(const StressConfig& c, const std::string& baseline_checkpoint,
                         const std::string& fusion_checkpoint, const std::string& identity);

}  // namespace trajfuse::sim
