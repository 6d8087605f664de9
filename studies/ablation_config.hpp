#pragma once
// The `ablation:` section of a run config (docs/run.md "Ablation table",
// issue 16 item 6): several fusion variants, each a fusion YAML, trained like
// the run's own fusion step (the run's training split, its frozen baseline,
// checkpoint chosen on the held-out split) and scored on the evaluation seeds
// per regime, also on the evaluation seeds of noisy scenario families that
// the run simulates only for this.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace trajfuse {
class ConfigKeys;
}

namespace trajfuse::sim {

struct StudyConfig;

struct AblationVariant {
  std::string name;    // a row of the table; file names under ablation/
  std::string config;  // fusion YAML, relative to the run config
};

struct StudyAblation {
  bool enabled = false;
  std::vector<AblationVariant> variants;
  // Families (<scenarios_dir>/<name>.yaml) simulated on the evaluation seeds
  // only and predicted by the run's frozen baseline: the second table.
  std::vector<std::string> noisy_families;
};

// Declares `ablation:` to a run config's table (absent: disabled); its
// `variants` entries are read strictly. Unknown keys and bad values throw
// InputError naming file, line and key path.
void declare_study_ablation(ConfigKeys& keys, StudyAblation& a);
// Throws InputError naming `where` and the key.
void validate_study_ablation(const StudyAblation& a, const std::string& where);
nlohmann::ordered_json study_ablation_json(const StudyAblation& a);
// Reads every variant's fusion YAML, before anything runs: the first bad one
// throws its InputError (file, line, key) with the variant named.
void check_ablation_variants(const StudyConfig& c);

}  // namespace trajfuse::sim
