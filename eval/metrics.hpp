#pragma once
// Per-sample displacement metrics (method.md section 9) and the nuScenes
// prediction-challenge definitions for K-mode predictors:
//   minADE_k / minFDE_k: min over the k most probable modes of ADE / FDE;
//   MissRateTopK_d: a sample misses if every one of its k most probable modes
//   has max_t |y_hat_t - Y_t| > d (d = 2 m by default).
// When a predictor has K < k modes, all K are used (as nuScenes does).
#include <span>
#include <vector>

#include "predictor/types.hpp"

namespace trajfuse {

struct Displacement {
  double ade = 0.0;        // mean_t |y_hat_t - Y_t|
  double fde = 0.0;        // |y_hat_T - Y_T|
  double max_error = 0.0;  // max_t |y_hat_t - Y_t|, for the miss rate
};

// `prediction` and `truth` must have the same number of points (>= 1); the
// callers validate that at the input edge.
Displacement displacement(const Trajectory& prediction, std::span<const Point2> truth);

struct TopKScore {
  double min_ade = 0.0;
  double min_fde = 0.0;
  bool miss = false;
};

// Mode indices by decreasing probability; equal probabilities keep file order,
// so the first of them counts as the more probable (as Prediction::most_probable).
std::vector<int> modes_by_probability(std::span<const double> probs);

// minADE_k, minFDE_k (each minimised on its own, as nuScenes does) and the
// miss flag over the first min(k, K) modes of `order`.
TopKScore top_k_score(std::span<const Displacement> per_mode, std::span<const int> order, int k,
                      double miss_threshold);

// Index of the smallest value; ties go to the lowest index (method.md section 8, k*).
int argmin_lowest_index(std::span<const double> values);

}  // namespace trajfuse
