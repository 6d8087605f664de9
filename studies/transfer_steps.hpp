#pragma once
// The child-process steps of a run's `transfer:` section (paper Table 2):
// per distinct predictor source its frozen predictions of the train+held-out
// and evaluation samples, then per fusion training seed train-fusion, fuse
// and evaluate. Everything is written flat under <run>/transfer/, named by
// the source's first entry (files below).
#include <cstdint>
#include <string>
#include <vector>

#include "studies/study_config.hpp"
#include "studies/study_pipeline.hpp"

namespace trajfuse::sim {

// The files of one source (entries with the same TransferPredictor::source_key).
struct TransferSource {
  std::string name;                 // the first entry's name
  std::vector<std::size_t> entries; // indices into StudyTransfer::predictors
  bool all_modes = false;           // some entry scores minADE_k, k > 1: fuse --all-modes
  std::string mode_policy = "all";  // those entries' fuse --mode-policy (they must agree)
  std::string baseline_model;       // transfer/<name>.context_net.json, or "" (none trained)
  std::string train_heldout;        // its predictions of data/train_heldout.jsonl
  std::string eval;                 // and of data/eval.jsonl
  std::string fusion(std::int64_t seed) const { return dir + "/" + name + ".fusion-seed-" + std::to_string(seed) + ".json"; }
  std::string fused(std::int64_t seed) const { return dir + "/" + name + ".fused-seed-" + std::to_string(seed) + ".jsonl"; }
  std::string evaluation(std::int64_t seed) const { return dir + "/" + name + ".eval-seed-" + std::to_string(seed); }
  std::string dir;                  // <run>/transfer
};

// The sources in the order of their first entries.
std::vector<TransferSource> transfer_sources(const StudyConfig& c, const std::string& out_dir);

// Appends the section's steps (none when it is disabled).
void append_transfer_steps(const StudyConfig& c, const std::string& out_dir, std::vector<StudyStep>& steps);

}  // namespace trajfuse::sim
