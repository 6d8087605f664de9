#include "closedloop/online_chain_factory.hpp"

#include <optional>

#include "predictor/baseline_registry.hpp"
#include "predictor/checkpoint.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

std::unique_ptr<OnlineChain> make_online_chain(const ClosedLoopRunOptions& o) {
  if (o.variant == OnlineVariant::oracle) return nullptr;
  std::unique_ptr<Predictor> baseline;
  std::optional<FusionModel> fusion;
  const bool needs_baseline = o.variant == OnlineVariant::baseline || o.variant == OnlineVariant::fused ||
                              o.variant == OnlineVariant::external;
  if (needs_baseline) {
    if (o.make_baseline) {
      baseline = o.make_baseline();
    } else if (o.variant == OnlineVariant::external) {
      if (o.external_command.empty()) throw InputError("variant external needs an external command (--external)");
      BaselineOptions b;
      b.external.command = o.external_command;
      b.external.dt = o.predictor.dt;
      b.external.history = o.predictor.history;
      baseline = make_predictor("external", b);
    } else {
      if (o.baseline_checkpoint.empty()) {
        throw InputError("variant " + to_string(o.variant) + " needs a baseline checkpoint (--baseline-checkpoint)");
      }
      BaselineOptions b;
      b.checkpoint = o.baseline_checkpoint;
      baseline = make_predictor("context_net", b);
    }
  }
  if (o.variant == OnlineVariant::fused) {
    if (o.fusion_checkpoint.empty()) throw InputError("variant fused needs a fusion checkpoint (--fusion-checkpoint)");
    fusion = load_checkpoint(o.fusion_checkpoint);
  }
  return std::make_unique<OnlineChain>(o.variant, o.predictor, std::move(baseline), std::move(fusion));
}

}  // namespace trajfuse::sim
