#pragma once
// The whole study of `trajfuse run` and the suite of `trajfuse regress`
// (configs/run.yaml, configs/regression.yaml, docs/run.md): which scenario
// families and seeds are simulated for training, held-out selection and
// evaluation, how the baseline and fusion are trained, and which closed-loop
// comparison follows. Train, held-out and evaluation seeds must be disjoint
// (the paper's protocol). Paths are relative to the config file's folder.
#include <cstdint>
#include <string>
#include <vector>

#include "studies/ablation_config.hpp"
#include "studies/transfer_config.hpp"

namespace YAML {
class Node;
}

namespace trajfuse::sim {

inline constexpr const char* kStudyConfigFormat = "trajfuse.run-config/1";
// A step of the full run.yaml study takes minutes (train-fusion the longest);
// two hours is far beyond any and still ends a hung one.
inline constexpr double kDefaultStepTimeout = 7200.0;  // s

struct StudySeeds {
  std::vector<std::int64_t> train = {1};
  std::vector<std::int64_t> heldout = {2};
  std::vector<std::int64_t> eval = {3};
};

struct StudyClosedLoop {
  bool enabled = true;
  std::vector<std::string> scenarios = {"conflict_highway_brake", "conflict_highway_cut_in", "conflict_merge_cut_in",
                                        "conflict_urban_red_light"};
  std::int64_t seed_from = 1;  // closed-loop seeds A..B, the same for every variant (paired)
  std::int64_t seed_to = 20;
  std::vector<std::string> predictors = {"none", "cv", "ekf_mean", "baseline", "fused", "oracle"};
  std::string config = "closed_loop.yaml";
};

// What `--quick` changes: a first look in about a minute.
struct StudyQuick {
  double duration = 20.0;
  int baseline_epochs = 2;
  int fusion_epochs = 5;
  std::int64_t closed_loop_seeds = 2;
};

struct StudyConfig {
  std::vector<std::string> families = {"highway", "stop_and_go", "onramp_merge", "urban_grid", "curves", "roundabout"};
  std::string scenarios_dir = "../scenarios";  // <dir>/<family>.yaml
  StudySeeds seeds;
  double duration = 90.0;  // s recorded per simulation (after the scenario's warm-up)
  int jobs = 2;            // simulations and closed-loop runs at once
  double job_timeout = 1800.0;  // s per simulation or closed-loop run
  // s per step after the simulations (training, prediction, evaluation, the
  // closed-loop study as a whole); then its process group is killed, exit 3.
  double step_timeout = kDefaultStepTimeout;
  std::string baseline_config = "context_net.yaml";
  int baseline_epochs = 0;  // 0: the baseline config's own
  std::string fusion_config = "fusion.yaml";
  int fusion_epochs = 0;    // 0: the fusion config's own
  std::string eval_config = "eval.yaml";
  StudyClosedLoop closed_loop;
  StudyTransfer transfer;  // paper Table 2 (studies/transfer_config.hpp); off unless the config has it
  StudyAblation ablation;  // variant x regime table (studies/ablation_config.hpp); off unless the config has it
  StudyQuick quick;

  // Where it was read from ("" = built-in defaults, paths then relative to
  // the working directory's configs/) and its bytes, for the run's identity.
  std::string file;
  std::string text;

  // Throws InputError naming `where` and the key.
  void validate(const std::string& where) const;
  // A path from the config resolved against its folder.
  std::string resolve(const std::string& relative) const;
  // The config with the quick sizes applied.
  StudyConfig quick_variant() const;
};

StudyConfig load_study_config(const std::string& path);
// From a mapping inside another file (the regression suite's `study:`);
// `key_path` prefixes the keys in errors.
StudyConfig study_config_from_node(const YAML::Node& node, const std::string& name, const std::string& key_path);
StudyConfig study_config_from_yaml(const std::string& text, const std::string& name);
// The resolved config as JSON (manifests, hashes); includes every default.
std::string study_config_json(const StudyConfig& c);

}  // namespace trajfuse::sim
