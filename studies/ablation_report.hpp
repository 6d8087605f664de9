#pragma once
// The ablation table of a run (issue 16 item 6): per variant of the
// `ablation:` section and per regime, the relative ADE improvement of the
// fused output over C_0 (1 - mean fused ADE / mean C_0 ADE) with its seeded
// bootstrap 95 % interval, read back from each variant's `trajfuse evaluate`
// (metrics.json, groups.<regime>.table1): the intervals are eval/'s, the
// regimes its truth labels, nothing is recomputed here. One table on the
// evaluation seeds, one on the noisy families' evaluation seeds.
#include <cmath>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/study_config.hpp"

namespace trajfuse::sim {

inline constexpr const char* kAblationFormat = "trajfuse.ablation/1";

struct AblationCell {
  double estimate = NAN, low = NAN, high = NAN;  // fractions; NaN: no such samples or no evaluation
  double baseline_ade = NAN, fused_ade = NAN;     // m
  std::int64_t count = 0;
};

struct AblationTable {
  std::string data;                     // "clean" (the evaluation seeds) or "noisy"
  std::vector<std::string> groups;      // "all", then the regimes
  std::vector<std::string> variants;
  std::vector<std::vector<AblationCell>> cells;  // [variant][group]
};

// The clean table, then the noisy one when the section names noisy families.
std::vector<AblationTable> read_ablation_tables(const StudyConfig& c, const std::string& out_dir);

// ablation.<clean|noisy>.<variant>.<group>.ade_improvement|ci_low|ci_high (fractions).
std::map<std::string, double> ablation_metrics(const std::vector<AblationTable>& tables);

// ablation/ablation.json.
nlohmann::ordered_json ablation_json(const StudyConfig& c, const std::vector<AblationTable>& tables);

// A cell as the report prints it: "7.55 [7.21, 7.89]" (percent), "n/a".
std::string ablation_cell_text(const AblationCell& cell);

}  // namespace trajfuse::sim
