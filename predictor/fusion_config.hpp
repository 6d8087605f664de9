#pragma once
// Every constant of the learned fusion (method.md sections 6 to 8). The
// defaults below are the one place they are defined in code;
// configs/fusion.yaml states them again for users, and a test checks that the
// two agree.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "predictor/dense_adam.hpp"
#include "predictor/features.hpp"

namespace trajfuse {

// Section 8: the four-term objective.
struct FusionObjectiveConfig {
  double smooth_l1_beta = 1.0;  // m; SmoothL1 is quadratic below beta
  double l_ce = 0.1;            // cross-entropy against the oracle label k*
  double l_base = 0.05;         // baseline retention, mean(1 - w_0)
  double l_guard = 1.0;         // guard, mean(max(0, f - b - guard_margin))
  double guard_margin = 0.05;
};

struct FusionConfig {
  // Section 6.
  FeatureFrame frame = FeatureFrame::kHeading;
  double std_floor = 1e-6;
  // Section 7.
  std::vector<int> hidden = {128, 128};
  // Section 8.
  FusionObjectiveConfig objective;
  AdamConfig adam;
  int epochs = 40;
  int batch_size = 512;
  int seed = 0;
  // Worker threads for training; each mini-batch is split into this many
  // fixed shards whose gradients are summed in shard order, so the result
  // depends on this number but never on scheduling.
  int threads = 2;

  void validate(const std::string& where) const;
};

FusionConfig load_fusion_config(const std::string& path);
FusionConfig fusion_config_from_yaml(const std::string& text, const std::string& name);
// The resolved config in the YAML file's nesting (also valid YAML input).
nlohmann::ordered_json fusion_config_to_json(const FusionConfig& c);

}  // namespace trajfuse
