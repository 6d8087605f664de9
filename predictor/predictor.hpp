#pragma once
// One interface for every baseline predictor (docs/architecture.md): all agents of
// one tick in, K trajectories with probabilities per agent out. The agents
// are Samples because a sample carries exactly what a predictor may look at:
// the target's history, its neighbours, the map ahead and the ego's plan. The
// `future` field is never read by a predictor.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "predictor/sample.hpp"

namespace trajfuse {

class Predictor {
 public:
  virtual ~Predictor() = default;
  // The registry name ("cv", "context_net", "file", "external").
  virtual std::string name() const = 0;
  // Fills out[i] for agents[i] (out is resized), each with `horizon` points
  // per mode and ids equal to the agents' ids. Throws InputError for bad
  // input and RuntimeFailure when the predictor itself fails.
  virtual void predict(std::span<const Sample> agents, int horizon, std::vector<Prediction>& out) = 0;
};

}  // namespace trajfuse
