#pragma once
// The fusion predictor as one object (method.md sections 2 to 7):
// history + baseline C_0 -> EKF candidates C_1..C_M -> features phi ->
// standardised -> MLP -> w = softmax(logits) -> fused = sum_k w_k C_k.
// Shared by `trajfuse fuse`, evaluation and the closed loop. Inputs and
// outputs are in the world frame; the fused trajectory is the convex
// combination of the world-frame candidates (the feature frame is a rigid
// motion, so this equals mapping the feature-frame combination back).
#include <array>
#include <span>
#include <vector>

#include "predictor/dense_network.hpp"
#include "predictor/dense_vector_forward.hpp"
#include "predictor/features.hpp"
#include "predictor/fusion_model.hpp"

namespace trajfuse {

struct FusionResult {
  // w_0 (baseline), w_1..w_M (EKF modes), then the extra candidates the
  // model has (follow, sharp left, sharp right: extra_candidate_names); the
  // first `count` entries are the weights, the rest 0.
  std::array<double, kMaxFusionCandidates> weights{};
  int count = kNumFusionCandidates;
  Trajectory fused;  // world frame, T points
  std::span<const double> used_weights() const { return {weights.data(), static_cast<std::size_t>(count)}; }
};

// Not thread-safe (it owns its scratch buffers): use one pipeline per thread.
class FusionPipeline {
 public:
  explicit FusionPipeline(FusionModel model);

  // One agent. history: config history points, baseline: horizon points.
  // Throws InputError on bad input. Allocation-free after construction.
  // `context` (neighbours, own length) feeds the extended variant's leader
  // block; without it the leader is "absent". The paper variant ignores it.
  void fuse(HistoryView history, const Trajectory& baseline, FusionResult& out,
            const AgentContext* context = nullptr);
  FusionResult fuse(HistoryView history, const Trajectory& baseline, const AgentContext* context = nullptr);

  // Many agents: the network runs on blocks of agents at once (each weight
  // loaded once per pair of agents). Same numbers as fuse() up to rounding.
  // `contexts`: empty, or one per agent.
  void fuse_batch(std::span<const HistoryView> histories, std::span<const Trajectory* const> baselines,
                  std::span<FusionResult> out, std::span<const AgentContext> contexts = {});

  // K-mode fusion (docs/fusion.md "K-mode fusion"): every mode of a K-mode
  // baseline is fused as C_0 with the same EKF candidates C_1..C_M, which are
  // computed once per agent. Column j fuses baselines[j] with the history and
  // context of agent agent_of[j] (columns of one agent must be adjacent); the
  // numbers are those of fuse_batch() with baselines[j] as the agent's C_0,
  // bit for bit, whatever the column's position in its block.
  void fuse_modes_batch(std::span<const HistoryView> histories, std::span<const std::size_t> agent_of,
                        std::span<const Trajectory* const> baselines, std::span<FusionResult> out,
                        std::span<const AgentContext> contexts = {});
  // One agent's K modes: out[k] is modes[k] fused (single-agent arithmetic, as fuse()).
  void fuse_modes(HistoryView history, std::span<const Trajectory> modes, std::span<FusionResult> out,
                  const AgentContext* context = nullptr);

  // When on, fuse_batch and fuse_modes_batch add up the seconds spent making
  // the candidates (FeatureBuilder::prepare: the EKF ones and the extended
  // variant's extra ones), so that a caller can tell
  // candidates from the network (trajfuse live's timing.json).
  void time_candidates(bool on) { time_candidates_ = on; }
  double candidate_seconds() const { return candidate_seconds_; }

  // The candidates, EKF state and frame of the last single-agent fuse() call.
  const FusionInputs& last_inputs() const { return inputs_; }
  const FusionModel& model() const { return model_; }
  const FeatureBuilder& feature_builder() const { return builder_; }

 private:
  void finish(const FusionInputs& inputs, const double* logits, bool gated, FusionResult& out) const;
  bool gated(HistoryView history) const;
  // fuse_batch and fuse_modes_batch: column j is (agent agent(j), baselines[j]).
  template <typename AgentOf>
  void run_columns(std::span<const HistoryView> histories, AgentOf agent, std::span<const Trajectory* const> baselines,
                   std::span<FusionResult> out, std::span<const AgentContext> contexts);

  FusionModel model_;
  FeatureBuilder builder_;
  DenseVectorForward vector_forward_;  // the single-agent network pass
  DenseVectorForward batch_forward_;   // blocks of agents in fuse_batch
  // Scratch, sized once.
  FusionInputs inputs_;
  BatchMatrix<double> features_;
  std::vector<FusionInputs> batch_inputs_;
  BatchMatrix<double> batch_features_;
  bool time_candidates_ = false;
  double candidate_seconds_ = 0.0;
};

}  // namespace trajfuse
