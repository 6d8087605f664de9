#pragma once
// The online prediction chain a closed-loop run asks for (its variant, the
// baseline and fusion checkpoints or the external command in its options):
// nullptr for the oracle, which predicts from the recorded futures. Pure (no
// libsumo), so it is in the closed loop's pure library.
#include <memory>

#include "closedloop/closed_loop.hpp"
#include "predictor/online_chain.hpp"

namespace trajfuse::sim {

// Throws InputError when the variant needs a checkpoint or command the
// options do not give.
std::unique_ptr<OnlineChain> make_online_chain(const ClosedLoopRunOptions& options);

}  // namespace trajfuse::sim
