#pragma once
// Observations and controls from a history alone (method.md section 2).
#include <Eigen/Core>
#include <array>

#include "predictor/predictor_config.hpp"
#include "predictor/types.hpp"

namespace trajfuse {

using Observation = Eigen::Vector4d;  // z_i = [x, y, theta, v]
using Control = Eigen::Vector2d;      // u_i = [a, omega]

// Fixed capacity: building observations never allocates.
struct Observations {
  int count = 0;
  std::array<Observation, kMaxSteps> z;
  std::array<Control, kMaxSteps> u;
};

// Requires history.size() between 2 and kMaxSteps and finite points (the
// callers validate at the edge). Fills `out` in place: this is the hot loop.
void build_observations(HistoryView history, const PredictorConfig& config, Observations& out);

}  // namespace trajfuse
