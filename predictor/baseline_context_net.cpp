#include "predictor/baseline_context_net.hpp"

#include "predictor/errors.hpp"

namespace trajfuse {

std::unique_ptr<Predictor> make_context_net_predictor(const std::string& checkpoint) {
  if (checkpoint.empty()) {
    throw InputError("predictor 'context_net' needs a checkpoint (context_net.checkpoint or --checkpoint); "
                     "train one with 'trajfuse train-baseline'");
  }
  return std::make_unique<ContextNetPredictor>(load_context_net(checkpoint));
}

}  // namespace trajfuse
