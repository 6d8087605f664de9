#pragma once
// The child-process steps of a run's `ablation:` section: the frozen
// baseline on the noisy families' evaluation samples, then per variant
// train-fusion, fuse and evaluate on the evaluation samples, and fuse and
// evaluate on the noisy ones. Files under <run>/ablation/ (below); a variant
// whose fusion YAML is the run's own fusion.config reuses the run's fusion
// model, fused file and evaluation instead of training it again.
#include <string>
#include <vector>

#include "studies/study_config.hpp"
#include "studies/study_pipeline.hpp"

namespace trajfuse::sim {

struct AblationFiles {
  std::string name;
  bool reuses_run = false;   // the run's own fusion step
  std::string model;         // ablation/<name>.fusion.json or models/fusion.json
  std::string fused;         // ablation/<name>.fused_eval.jsonl or predictions/fused_eval.jsonl
  std::string evaluation;    // ablation/<name>.eval or evaluation/fused
  std::string fused_noisy;   // ablation/<name>.fused_noisy.jsonl
  std::string evaluation_noisy;  // ablation/<name>.eval_noisy
};

// ablation/: the noisy simulations' folder, their evaluation samples and the baseline's predictions of them.
std::string ablation_dir(const std::string& out_dir);
std::string ablation_noisy_samples(const std::string& out_dir);
std::string ablation_noisy_baseline(const std::string& out_dir);

// One per variant, in config order.
std::vector<AblationFiles> ablation_files(const StudyConfig& c, const std::string& out_dir);

// Appends the section's steps (none when it is disabled).
void append_ablation_steps(const StudyConfig& c, const std::string& out_dir, std::vector<StudyStep>& steps);

}  // namespace trajfuse::sim
