#include "predictor/baseline_cv.hpp"

#include "predictor/errors.hpp"

namespace trajfuse {

void ConstantVelocityPredictor::predict(std::span<const Sample> agents, int horizon,
                                        std::vector<Prediction>& out) {
  out.resize(agents.size());
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const auto& h = agents[i].history;
    if (h.empty()) throw InputError("sample '" + agents[i].id + "' has an empty history");
    const Point2 now = h.back();
    const Point2 step = h.size() >= 2 ? Point2(h[h.size() - 1] - h[h.size() - 2]) : Point2::Zero();
    Prediction& p = out[i];
    p.id = agents[i].id;
    p.modes.resize(1);
    p.modes[0].resize(horizon, 2);
    for (int t = 0; t < horizon; ++t) p.modes[0].row(t) = (now + step * (t + 1)).transpose();
    p.probs.assign(1, 1.0);
  }
}

}  // namespace trajfuse
