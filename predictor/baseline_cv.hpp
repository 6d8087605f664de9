#pragma once
// Constant velocity from the last two history points: the reference baseline.
#include "predictor/predictor.hpp"

namespace trajfuse {

class ConstantVelocityPredictor final : public Predictor {
 public:
  std::string name() const override { return "cv"; }
  // With a single history point the agent is predicted to stand still.
  void predict(std::span<const Sample> agents, int horizon, std::vector<Prediction>& out) override;
};

}  // namespace trajfuse
