#pragma once
// The `transfer:` section of a run config (docs/run.md "Transfer across
// predictors", paper Table 2): several frozen baseline predictors, each fused
// with the EKF candidates by fusion models trained with several seeds, and
// the ADE/FDE reduction reported as mean +- std over the seeds.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace trajfuse {
class ConfigKeys;
}

namespace trajfuse::sim {

// One row of the table. `predictor`:
//   context_net  without `config`: the run's own frozen baseline (its
//                predictions are reused); with `config`: another context_net
//                trained by the section on the run's train / held-out split
//                (e.g. without map and neighbours);
//   file         predictions JSONL: `path` of exactly the run's train +
//                held-out samples (data/train_heldout.jsonl), `eval_path` of
//                exactly its evaluation samples (`predict --predictor file`
//                refuses a record of any other sample);
//   external     the process `command` (docs/external_predictor.md).
// top_k 1 scores the fused most probable mode (ADE / FDE, Table 1); top_k > 1
// fuses every mode (K-mode fusion) and scores minADE_k / minFDE_k, the modes
// made by `mode_policy` (fuse --mode-policy: all or diverse, docs/fusion.md).
struct TransferPredictor {
  std::string name;
  std::string predictor = "context_net";
  std::string config;   // context_net: baseline config, relative to the run config
  std::string path;     // file
  std::string command;  // external
  int top_k = 1;
  std::string eval_path;  // file: the evaluation samples' predictions
  std::string mode_policy = "all";  // top_k > 1 only
  // Entries with the same source share the baseline, its predictions and the
  // fusion models (e.g. context_net top-1 and K = 5): only the scoring differs.
  std::string source_key() const { return predictor + "|" + config + "|" + path + "|" + eval_path + "|" + command; }
};

struct StudyTransfer {
  bool enabled = false;
  std::vector<std::int64_t> seeds = {0, 1, 2};  // fusion training seeds (training.seed)
  std::vector<TransferPredictor> predictors;
};

// Declares `transfer:` to a run config's table (absent: disabled); its
// `predictors` entries are read strictly, each with its own table. Unknown
// keys and bad values throw InputError naming file, line and key path.
void declare_study_transfer(ConfigKeys& keys, StudyTransfer& t);
// Throws InputError naming `where` and the key.
void validate_study_transfer(const StudyTransfer& t, const std::string& where);
nlohmann::ordered_json study_transfer_json(const StudyTransfer& t);
// Every top_k > 1 must be one of the evaluation config's top_k, or its row
// would have no minADE_k to read back: InputError naming `eval_config` otherwise.
void check_transfer_top_k(const StudyTransfer& t, const std::vector<int>& eval_top_k, const std::string& eval_config);

}  // namespace trajfuse::sim
