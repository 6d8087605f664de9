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
  // The baseline's other modes as candidates (features.hpp), last. Written
  // into checkpoints only when enabled (format 5).
  BaselineModesConfig baseline_modes;
  // Training only: the guard weight of the extended variant's objective, in
  // place of objective.l_guard, so that `variant: paper` in the same file is
  // still the paper's objective. Absent: objective.l_guard. Written into
  // checkpoints only when set.
  std::optional<double> l_guard;
  // Training only, the same way: the SmoothL1 beta of the extended variant's
  // objective (and of the guard's baseline loss). A beta well below the
  // errors makes the loss nearly the L1 distance, closer to the ADE that is
  // reported than the paper's beta of 1 m, under which most errors (below
  // 1 m) count squared and a few large ones decide the fit.
  std::optional<double> smooth_l1_beta;
  // Sample weights (N / (R n_r))^regime_balance by the truth-labelled regime
  // of method.md section 9 (the samples' `regime`), normalised to mean 1:
  // 0 = every sample alike (the paper), 1 = every regime alike.
  double regime_balance = 0.0;
  // Training only: this share of the held-out samples (whole agents, by a
  // hash of scene and agent) trains the network too; the rest chooses the
  // checkpoint (move_heldout_share in fusion_data.hpp). Why: the baseline
  // learnt from the training split, so its predictions there are better than
  // anywhere else (in-sample), and a fusion fitted only there learns to
  // trust C_0 more than it deserves; on the held-out split the baseline is
  // as it will be at evaluation. 0: the paper's protocol.
  double heldout_fit = 0.0;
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
  bool baseline_modes() const { return !is_paper() && extended.baseline_modes.enabled; }
  // How many of the baseline's modes besides C_0 are candidates (0: none).
  int baseline_alternatives() const { return baseline_modes() ? extended.baseline_modes.count : 0; }
  double regime_balance() const { return is_paper() ? 0.0 : extended.regime_balance; }
  double heldout_fit() const { return is_paper() ? 0.0 : extended.heldout_fit; }
  // The objective training uses: `objective`, with the extended variant's
  // own guard weight when it has one.
  FusionObjectiveConfig training_objective() const {
    FusionObjectiveConfig o = objective;
    if (!is_paper() && extended.l_guard) o.l_guard = *extended.l_guard;
    if (!is_paper() && extended.smooth_l1_beta) o.smooth_l1_beta = *extended.smooth_l1_beta;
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

// The names of the candidates the config fuses, in the network's output
// order: baseline, the EKF modes, then extra_candidate_names.
std::vector<std::string> candidate_names(const FusionConfig& fusion);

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
