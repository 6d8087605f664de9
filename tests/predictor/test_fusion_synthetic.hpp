#pragma once
// Synthetic samples for the fusion tests and benchmarks: agents drive a
// unicycle with a constant acceleration and yaw rate drawn from one of five
// regimes (cruise, accelerate, brake, turn left, turn right) and keep the same
// controls in the future, so the best candidate is predictable from the
// history. The baseline extrapolates the last history step at constant
// velocity (most probable of two modes), so it misses every non-CV regime.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "predictor/dense_rng.hpp"
#include "predictor/math.hpp"
#include "predictor/sample.hpp"

namespace trajfuse::test {

struct SyntheticSet {
  std::vector<Sample> samples;
  std::vector<Prediction> baselines;  // same order and ids
};

inline double gaussian(SeededRandom& rng) {
  // Box-Muller; 1 - u keeps the logarithm finite.
  const double u = 1.0 - rng.uniform01(), v = rng.uniform01();
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * kPi * v);
}

inline Trajectory constant_velocity(const std::vector<Point2>& history, int horizon, double factor) {
  const Point2 now = history.back();
  const Point2 step = factor * (now - history[history.size() - 2]);
  Trajectory t(horizon, 2);
  for (int i = 0; i < horizon; ++i) t.row(i) = (now + (i + 1) * step).transpose();
  return t;
}

// n samples cycling through the regimes; ids "<prefix>-<i>".
inline SyntheticSet make_synthetic_set(const std::string& prefix, int n, std::uint64_t seed,
                                       int history = 8, int horizon = 6, double dt = 0.5) {
  static constexpr std::array<std::array<double, 2>, 5> kControls = {
      {{0.0, 0.0}, {2.0, 0.0}, {-3.0, 0.0}, {0.0, 0.25}, {0.0, -0.25}}};
  static constexpr std::array<const char*, 5> kNames = {"cv", "accel", "decel", "left", "right"};
  SeededRandom rng(seed);
  SyntheticSet set;
  for (int i = 0; i < n; ++i) {
    const int regime = i % 5;
    const double a = kControls[regime][0] + rng.uniform(-0.3, 0.3);
    const double omega = kControls[regime][1] + rng.uniform(-0.03, 0.03);
    double v = rng.uniform(6.0, 14.0), theta = rng.uniform(-kPi, kPi);
    Point2 p(rng.uniform(-100.0, 100.0), rng.uniform(-100.0, 100.0));
    std::vector<Point2> points = {p};
    for (int t = 1; t < history + horizon; ++t) {
      const double v_mid = std::max(v + a * dt / 2.0, 0.0);
      const double th_mid = theta + omega * dt / 2.0;
      p += Point2(v_mid * std::cos(th_mid) * dt, v_mid * std::sin(th_mid) * dt);
      theta += omega * dt;
      v = std::max(v + a * dt, 0.0);
      points.push_back(p);
    }
    Sample s;
    s.id = prefix + "-" + std::to_string(i);
    s.source = "synthetic";
    s.dt = dt;
    s.regime = kNames[regime];
    for (int t = 0; t < history; ++t) {
      s.history.push_back(points[t] + 0.03 * Point2(gaussian(rng), gaussian(rng)));
    }
    s.future.assign(points.begin() + history, points.end());
    Prediction pred;
    pred.id = s.id;
    pred.modes = {constant_velocity(s.history, horizon, 1.0), constant_velocity(s.history, horizon, 0.5)};
    pred.probs = {0.7, 0.3};
    set.samples.push_back(std::move(s));
    set.baselines.push_back(std::move(pred));
  }
  return set;
}

}  // namespace trajfuse::test
