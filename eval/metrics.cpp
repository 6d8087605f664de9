#include "eval/metrics.hpp"

#include <algorithm>
#include <numeric>

namespace trajfuse {

Displacement displacement(const Trajectory& prediction, std::span<const Point2> truth) {
  Displacement d;
  const Eigen::Index n = prediction.rows();
  double sum = 0.0;
  for (Eigen::Index t = 0; t < n; ++t) {
    const double e = (prediction.row(t).transpose() - truth[static_cast<std::size_t>(t)]).norm();
    sum += e;
    d.max_error = std::max(d.max_error, e);
    if (t == n - 1) d.fde = e;
  }
  d.ade = sum / static_cast<double>(n);
  return d;
}

std::vector<int> modes_by_probability(std::span<const double> probs) {
  std::vector<int> order(probs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return probs[static_cast<std::size_t>(a)] > probs[static_cast<std::size_t>(b)]; });
  return order;
}

TopKScore top_k_score(std::span<const Displacement> per_mode, std::span<const int> order, int k,
                      double miss_threshold) {
  TopKScore s;
  const std::size_t n = std::min(order.size(), static_cast<std::size_t>(std::max(k, 1)));
  s.miss = true;
  for (std::size_t i = 0; i < n; ++i) {
    const Displacement& d = per_mode[static_cast<std::size_t>(order[i])];
    if (i == 0 || d.ade < s.min_ade) s.min_ade = d.ade;
    if (i == 0 || d.fde < s.min_fde) s.min_fde = d.fde;
    if (d.max_error <= miss_threshold) s.miss = false;
  }
  return s;
}

int argmin_lowest_index(std::span<const double> values) {
  int best = 0;
  for (std::size_t i = 1; i < values.size(); ++i) {
    if (values[i] < values[static_cast<std::size_t>(best)]) best = static_cast<int>(i);
  }
  return best;
}

}  // namespace trajfuse
