#pragma once
// Registry hook for `context_net` (predictor/context_net.hpp holds the model).
#include <memory>
#include <string>

#include "predictor/context_net.hpp"

namespace trajfuse {

// Loads the checkpoint; InputError naming the file when it is missing or bad.
std::unique_ptr<Predictor> make_context_net_predictor(const std::string& checkpoint);

}  // namespace trajfuse
