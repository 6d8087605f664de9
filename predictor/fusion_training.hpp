#pragma once
// Training of the fusion network (method.md section 8): Adam on mini-batches
// shuffled from the seed, float arithmetic, each batch split into
// config.threads fixed shards run in parallel and summed in shard order (so
// the result is byte-identical run to run), held-out ADE after every epoch,
// and the epoch with the lowest held-out ADE kept. Only the training and
// held-out sets are passed in: the evaluation set cannot be read.
#include <functional>

#include "predictor/fusion_data.hpp"
#include "predictor/fusion_model.hpp"

namespace trajfuse {

// Called after each epoch with its record and its wall time in seconds.
using EpochCallback = std::function<void(const EpochRecord&, double seconds)>;

// Returns the model with the kept network cast to double; provenance is left
// for the caller. Throws InputError on an empty training or held-out set.
FusionModel train_fusion(const PredictorConfig& predictor, const FusionConfig& config,
                         const FusionDataset& train, const FusionDataset& heldout,
                         const EpochCallback& on_epoch = {});

// Fused ADE and FDE (means over samples) of `network` on standardised
// features, in the feature frame; also used for the per-epoch check.
struct AdeFde {
  double ade = 0.0;
  double fde = 0.0;
};
// `gated` (extended variant): samples whose output is C_0 by the standstill gate.
template <class Scalar>
AdeFde evaluate_fusion(const DenseNetwork<Scalar>& network, const BatchMatrix<Scalar>& features,
                       const BatchMatrix<Scalar>& candidates, const BatchMatrix<Scalar>& targets,
                       const std::vector<char>* gated = nullptr);

// Regime-balance sample weights (FusionConfig::regime_balance, mean 1 over
// the samples not gated, or over all of them with include_gated, i.e.
// extended.standstill_gate.train_on_gated); empty when the balance is 0.
// InputError when a sample has no regime label.
std::vector<double> regime_weights(const FusionDataset& train, double balance, bool include_gated = false);

}  // namespace trajfuse
