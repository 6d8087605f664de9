#pragma once
// Every tunable number of `trajfuse evaluate` (method.md section 9 and the
// issue's report settings). The defaults below are the one place they are
// defined in code; configs/eval.yaml states them again for users, and a test
// checks that the two agree.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formats/regime.hpp"
#include "eval/warnings.hpp"

namespace trajfuse {

struct EvalConfig {
  // method.md section 9, "Per regime": thresholds of label_regime.
  RegimeConfig regime;

  // nuScenes prediction metrics: minADE_k, minFDE_k and MissRateTopK_<miss_threshold>.
  std::vector<int> top_k = {1, 5};
  double miss_threshold = 2.0;  // m; a mode misses if its max pointwise error exceeds it

  // Input consistency: the fused record's "baseline" must equal the baseline
  // file's most probable mode to this many metres, and fusion weights must sum
  // to 1 to this tolerance.
  double baseline_tolerance = 1e-6;  // m
  double weight_sum_tolerance = 1e-6;

  // Relative improvement of fused over baseline: percentile bootstrap over samples.
  int bootstrap_resamples = 1000;
  unsigned long long bootstrap_seed = 0;
  double bootstrap_confidence = 0.95;

  // Figures: qualitative examples per regime (Figure 5 style), picked at the
  // quantiles (i + 0.5) / n of the improvement ranking, i = 0..n-1.
  int examples_per_regime = 3;
  // Error CDF polylines keep at most this many points (evenly spaced ranks).
  int cdf_max_points = 400;

  // Collision warnings (method.md section 10), section `warnings:`.
  WarningConfig warnings;

  // Throws InputError naming the offending key.
  void validate(const std::string& where) const;
};

// Reads configs/eval.yaml's layout; unknown keys and wrong types are errors
// naming file, line and key path. Missing keys keep their defaults.
EvalConfig load_eval_config(const std::string& path);
EvalConfig eval_config_from_yaml(const std::string& text, const std::string& name);

// The regime section alone, for tools that only label regimes.
RegimeConfig load_regime_config(const std::string& path);

// The resolved config in the YAML file's nesting, for metrics.json and hashing.
nlohmann::ordered_json eval_config_to_json(const EvalConfig& c);

}  // namespace trajfuse
