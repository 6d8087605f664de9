#pragma once
// Every constant of the learned fusion (method.md sections 6 to 8). The
// defaults below are the one place they are defined in code;
// configs/fusion.yaml states them again for users, and a test checks that the
// two agree.
#include <nlohmann/json.hpp>
#include <optional>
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

// Beyond the paper (issue 16, docs/fusion.md "Variants"). `paper` is
// method.md exactly; `extended` switches on the pieces below. Only the
// extended variant writes the keys below into its checkpoint (format /2), so a
// paper checkpoint is byte for byte what it was before variants existed.
enum class FusionVariant { kPaper, kExtended };
std::string fusion_variant_name(FusionVariant v);

// StandstillGateConfig and LeaderContextConfig live in features.hpp.
struct ExtendedFusionConfig {
  StandstillGateConfig standstill_gate;
  LeaderContextConfig leader;
  MapContextConfig map;
  // The follow candidate (follow_candidate.hpp): a seventh candidate, found
  // with `leader`'s search rules. Written into checkpoints only when enabled
  // (format 3), so format-2 files stay byte for byte what they were.
  FollowCandidateConfig follow;
  // The two sharp-turn candidates (features.hpp), after the follow
  // candidate. Written into checkpoints only when enabled (format 4).
  SharpTurnConfig sharp_turns;
  // Training only: the guard weight of the extended variant's objective, in
  // place of objective.l_guard, so that `variant: paper` in the same file is
  // still the paper's objective. Absent: objective.l_guard. Written into
  // checkpoints only when set.
  std::optional<double> l_guard;
  // Sample weights (N / (R n_r))^regime_balance by the truth-labelled regime
  // of method.md section 9 (the samples' `regime`), normalised to mean 1:
  // 0 = every sample alike (the paper), 1 = every regime alike.
  double regime_balance = 0.0;
};

struct FusionConfig {
  FusionVariant variant = FusionVariant::kPaper;
  ExtendedFusionConfig extended;
  bool is_paper() const { return variant == FusionVariant::kPaper; }
  bool standstill_gate() const { return !is_paper() && extended.standstill_gate.enabled; }
  bool leader_context() const { return !is_paper() && extended.leader.enabled; }
  bool map_context() const { return !is_paper() && extended.map.enabled; }
  bool follow_candidate() const { return !is_paper() && extended.follow.enabled; }
  bool sharp_turns() const { return !is_paper() && extended.sharp_turns.enabled; }
  double regime_balance() const { return is_paper() ? 0.0 : extended.regime_balance; }
  // The objective training uses: `objective`, with the extended variant's
  // own guard weight when it has one.
  FusionObjectiveConfig training_objective() const {
    FusionObjectiveConfig o = objective;
    if (!is_paper() && extended.l_guard) o.l_guard = *extended.l_guard;
    return o;
  }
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
// `variant` absent from the text means the built-in default, except when
// `absent_variant` is given (a format-1 checkpoint predates variants: paper).
FusionConfig fusion_config_from_yaml(const std::string& text, const std::string& name);
FusionConfig fusion_config_from_yaml(const std::string& text, const std::string& name,
                                     FusionVariant absent_variant);
// The resolved config in the YAML file's nesting (also valid YAML input). The
// paper variant writes exactly the keys it had before variants existed (no
// `variant`, no `extended`): its checkpoints stay byte-identical.
nlohmann::ordered_json fusion_config_to_json(const FusionConfig& c);

}  // namespace trajfuse
