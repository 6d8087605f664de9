#pragma once
// A trained fusion model: everything the forward pass needs (the predictor
// config that made the candidates, the fusion config, the feature statistics,
// the network) plus the training summary and provenance that the checkpoint
// records (docs/checkpoint.md).
#include <nlohmann/json.hpp>
#include <vector>

#include "predictor/dense_network.hpp"
#include "predictor/features.hpp"
#include "predictor/fusion_config.hpp"
#include "predictor/fusion_objective.hpp"
#include "predictor/predictor_config.hpp"

namespace trajfuse {

struct EpochRecord {
  int epoch = 0;            // 1-based
  ObjectiveTerms terms;     // means over the epoch's training samples
  double loss = 0.0;        // terms.total(objective)
  double heldout_ade = 0.0; // m, fused output on the held-out set
  double heldout_fde = 0.0;
};

struct TrainingSummary {
  int epochs = 0;
  int best_epoch = 0;        // the epoch kept: lowest held-out ADE
  double heldout_ade = 0.0;  // of the kept network, recomputed in double precision
  double heldout_fde = 0.0;
  double heldout_baseline_ade = 0.0;  // C_0 alone, for comparison
  double heldout_oracle_ade = 0.0;    // best of C_0..C_M per sample
  int train_samples = 0;
  int heldout_samples = 0;
  std::vector<EpochRecord> history;
};

struct FusionModel {
  PredictorConfig predictor;
  FusionConfig fusion;
  FeatureStats stats;
  DenseNetwork<double> network;  // phi (standardised) -> layout().candidates() logits
  TrainingSummary training;
  nlohmann::ordered_json provenance = nlohmann::ordered_json::object();

  FeatureLayout layout() const {
    const int alternatives = fusion.baseline_alternatives();
    return FeatureLayout{predictor.horizon, kNumModes,
                         (fusion.leader_context() ? kLeaderContextSize : 0) +
                             (fusion.map_context() ? kMapContextSize : 0) + (alternatives > 0 ? 1 + alternatives : 0),
                         (fusion.follow_candidate() ? 1 : 0) + (fusion.sharp_turns() ? 2 : 0) + alternatives};
  }
};

// The feature builder a fusion config asks for (the leader block only in the
// extended variant with leader context on).
inline FeatureBuilder make_feature_builder(const PredictorConfig& predictor, const FusionConfig& fusion) {
  if (fusion.is_paper()) return FeatureBuilder(predictor, fusion.frame);
  return FeatureBuilder(predictor, fusion.frame, fusion.leader_context() ? &fusion.extended.leader : nullptr,
                        fusion.map_context() ? &fusion.extended.map : nullptr,
                        fusion.follow_candidate() ? &fusion.extended.follow : nullptr, &fusion.extended.leader,
                        fusion.sharp_turns() ? &fusion.extended.sharp_turns : nullptr,
                        fusion.baseline_modes() ? &fusion.extended.baseline_modes : nullptr);
}

}  // namespace trajfuse
