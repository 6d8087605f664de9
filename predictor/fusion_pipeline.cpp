#include "predictor/fusion_pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "predictor/errors.hpp"

namespace trajfuse {

namespace {
// Agents per network call in fuse_batch; keeps Eigen's packing buffers on the stack.
constexpr int kBatchBlock = 32;
}  // namespace

FusionPipeline::FusionPipeline(FusionModel model)
    : model_(std::move(model)), builder_(make_feature_builder(model_.predictor, model_.fusion)),
      vector_forward_(model_.network),
      batch_forward_(model_.network) {
  const int length = builder_.layout().length();
  const int candidates = builder_.layout().candidates();
  if (model_.network.input_size() != length || model_.network.output_size() != candidates ||
      model_.stats.size() != length) {
    throw InputError("fusion model does not match its feature layout (" + std::to_string(length) +
                     " features, " + std::to_string(candidates) + " candidates)");
  }
  features_.setZero(length, 1);
  batch_inputs_.resize(kBatchBlock);
  batch_features_.setZero(length, kBatchBlock);
  batch_forward_.forward_batch(batch_features_);  // sizes its buffers once
}

bool FusionPipeline::gated(HistoryView history) const {
  return model_.fusion.standstill_gate() &&
         is_standing(history, model_.fusion.extended.standstill_gate, model_.predictor.dt);
}

void FusionPipeline::finish(const FusionInputs& inputs, const double* logits, bool gated,
                            FusionResult& out) const {
  // w = softmax(l), shifted by max(l).
  const int count = builder_.layout().candidates();
  out.count = count;
  out.weights.fill(0.0);
  double m = logits[0];
  for (int k = 1; k < count; ++k) m = std::max(m, logits[k]);
  double total = 0.0;
  for (int k = 0; k < count; ++k) {
    out.weights[k] = std::exp(logits[k] - m);
    total += out.weights[k];
  }
  for (int k = 0; k < count; ++k) out.weights[k] /= total;
  if (gated) {
    // Standstill gate: exactly C_0 (a softmax never gives an exact zero).
    out.weights.fill(0.0);
    out.weights[0] = 1.0;
  }
  const int horizon = builder_.layout().horizon;
  out.fused.setZero(horizon, 2);
  for (int k = 0; k < count; ++k) out.fused += out.weights[k] * inputs.world[k];
}

void FusionPipeline::fuse(HistoryView history, const Trajectory& baseline, FusionResult& out,
                          const AgentContext* context) {
  const auto length = static_cast<std::size_t>(features_.rows());
  std::span<double> phi(features_.data(), length);
  builder_.build(history, baseline, inputs_, phi, context);
  model_.stats.standardize(phi);
  finish(inputs_, vector_forward_.forward(phi).data(), gated(history), out);
}

FusionResult FusionPipeline::fuse(HistoryView history, const Trajectory& baseline, const AgentContext* context) {
  FusionResult out;
  fuse(history, baseline, out, context);
  return out;
}

void FusionPipeline::fuse_modes(HistoryView history, std::span<const Trajectory> modes,
                                std::span<FusionResult> out, const AgentContext* context) {
  if (modes.size() != out.size()) throw InputError("fuse_modes: modes and outputs differ in count");
  const auto length = static_cast<std::size_t>(features_.rows());
  std::span<double> phi(features_.data(), length);
  builder_.prepare(history, inputs_, context);
  const bool gate = gated(history);
  for (std::size_t k = 0; k < modes.size(); ++k) {
    builder_.assemble(history, modes[k], inputs_, phi, context);  // only C_0 changes between modes
    model_.stats.standardize(phi);
    finish(inputs_, vector_forward_.forward(phi).data(), gate, out[k]);
  }
}

void FusionPipeline::fuse_batch(std::span<const HistoryView> histories,
                                std::span<const Trajectory* const> baselines,
                                std::span<FusionResult> out, std::span<const AgentContext> contexts) {
  if (histories.size() != baselines.size()) {
    throw InputError("fuse_batch: histories, baselines, contexts and outputs differ in count");
  }
  run_columns(histories, [](std::size_t j) { return j; }, baselines, out, contexts);
}

void FusionPipeline::fuse_modes_batch(std::span<const HistoryView> histories, std::span<const std::size_t> agent_of,
                                      std::span<const Trajectory* const> baselines, std::span<FusionResult> out,
                                      std::span<const AgentContext> contexts) {
  if (agent_of.size() != baselines.size()) throw InputError("fuse_modes_batch: agent_of and baselines differ in count");
  for (std::size_t j = 0; j < agent_of.size(); ++j) {
    if (agent_of[j] >= histories.size()) throw InputError("fuse_modes_batch: column names an agent out of range");
  }
  run_columns(histories, [agent_of](std::size_t j) { return agent_of[j]; }, baselines, out, contexts);
}

template <typename AgentOf>
void FusionPipeline::run_columns(std::span<const HistoryView> histories, AgentOf agent,
                                 std::span<const Trajectory* const> baselines, std::span<FusionResult> out,
                                 std::span<const AgentContext> contexts) {
  if (baselines.size() != out.size() || (!contexts.empty() && contexts.size() != histories.size())) {
    throw InputError("fuse_batch: histories, baselines, contexts and outputs differ in count");
  }
  const auto length = static_cast<std::size_t>(batch_features_.rows());
  const std::size_t total = baselines.size();
  const auto context_of = [&](std::size_t a) { return contexts.empty() ? nullptr : &contexts[a]; };
  for (std::size_t begin = 0; begin < total; begin += kBatchBlock) {
    const auto n = static_cast<Eigen::Index>(std::min<std::size_t>(kBatchBlock, total - begin));
    for (Eigen::Index j = 0; j < n; ++j) {
      const std::size_t col = begin + static_cast<std::size_t>(j), a = agent(col);
      std::span<double> phi(batch_features_.col(j).data(), length);
      // The EKF runs once per agent: a column of the same agent as the one
      // before it copies that column's prepared inputs (C_0 is replaced).
      if (j > 0 && agent(col - 1) == a) {
        batch_inputs_[j] = batch_inputs_[j - 1];
      } else if (time_candidates_) {
        const auto t0 = std::chrono::steady_clock::now();
        builder_.prepare(histories[a], batch_inputs_[j], context_of(a));
        candidate_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      } else {
        builder_.prepare(histories[a], batch_inputs_[j], context_of(a));
      }
      builder_.assemble(histories[a], *baselines[col], batch_inputs_[j], phi, context_of(a));
      model_.stats.standardize(phi);
    }
    if (n < kBatchBlock) batch_features_.rightCols(kBatchBlock - n).setZero();  // unused columns stay finite
    const auto& logits = batch_forward_.forward_batch(batch_features_);
    for (Eigen::Index j = 0; j < n; ++j) {
      const std::size_t col = begin + static_cast<std::size_t>(j);
      finish(batch_inputs_[j], logits.col(j).data(), gated(histories[agent(col)]), out[col]);
    }
  }
}

}  // namespace trajfuse
