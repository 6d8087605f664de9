#pragma once
// Two hand-built samples whose every metric is derived by hand (docs in the
// comments), shared by the evaluation core and CLI tests.
//
// Both histories stand still at the origin (8 equal points). Then the EKF
// state is exactly [0, 0, 0, 0] (every innovation is 0), a_rep = omega_rep = 0,
// and the candidates are: CV, Decel, Left, Right stay at the origin; Accel
// (a = 1.5) moves along +x as x(t) = 0.75 t^2 (midpoint rule is exact for
// constant acceleration): 0.1875, 0.75, 1.6875, 3, 4.6875, 6.75 at t = 0.5..3.
// Mode scores: CV 1.2, Accel = Decel = -0.5/0.9, Left = Right = -0.05/0.08.
//
// Sample A ("a", regime left empty, labelled accel: v_now 0, v_end 4.125 m/s):
//   truth = the Accel candidate. Baseline: 2 modes, p = 0.7: truth + (0, 2.5);
//   p = 0.3: truth + (0, 0.2). Fused: truth + (0, 0.5), w = [.5, .1, .1, .1, .1, .1].
// Sample B ("b", regime "stationary"): truth = 6 x (1, 0). Baseline: 1 mode
//   6 x (1, 1), no probs. Fused: 6 x (1, 0.5), w = [1, 0, 0, 0, 0, 0].
#include <cmath>
#include <string>

namespace trajfuse::test {

inline const std::string kHistory = "[[0,0],[0,0],[0,0],[0,0],[0,0],[0,0],[0,0],[0,0]]";
inline constexpr double kAccelX[6] = {0.1875, 0.75, 1.6875, 3.0, 4.6875, 6.75};

inline std::string accel_points(double dy) {
  std::string s = "[";
  for (int t = 0; t < 6; ++t) {
    s += (t ? "," : "") + std::string("[") + std::to_string(kAccelX[t]) + "," + std::to_string(dy) + "]";
  }
  return s + "]";
}

inline std::string repeat_point(double x, double y) {
  std::string s = "[";
  for (int t = 0; t < 6; ++t) s += (t ? "," : "") + std::string("[") + std::to_string(x) + "," + std::to_string(y) + "]";
  return s + "]";
}

// Samples carry fields evaluation skips (neighbours, map) to exercise the reader.
inline std::string fixture_samples() {
  return "{\"id\":\"a\",\"source\":\"test\",\"dt\":0.5,\"history\":" + kHistory + ",\"future\":" +
         accel_points(0.0) +
         ",\"neighbors\":[{\"id\":\"n\\\"1\",\"history\":[[1,2]],\"heading\":0,\"speed\":1,\"size\":[4,2]}],"
         "\"map\":[{\"lane\":\"l{[\",\"centerline\":[[0,0],[1e3,-2.5E-1]]}],\"ego_future\":null,\"regime\":\"\"}\n"
         "\n"
         "{\"id\":\"b\",\"history\":" + kHistory + ",\"future\":" + repeat_point(1, 0) +
         ",\"regime\":\"stationary\",\"map\":[],\"flag\":true}\n";
}

inline std::string fixture_baseline() {
  return "{\"id\":\"b\",\"modes\":[" + repeat_point(1, 1) + "]}\n"
         "{\"id\":\"a\",\"modes\":[" + accel_points(2.5) + "," + accel_points(0.2) + "],\"probs\":[0.7,0.3]}\n";
}

inline std::string fixture_fused() {
  return "{\"id\":\"a\",\"weights\":[0.5,0.1,0.1,0.1,0.1,0.1],\"fused\":" + accel_points(0.5) +
         ",\"baseline\":" + accel_points(2.5) + "}\n"
         "{\"id\":\"b\",\"weights\":[1,0,0,0,0,0],\"fused\":" + repeat_point(1, 0.5) +
         ",\"baseline\":" + repeat_point(1, 1) + "}\n";
}

// Mode probabilities of the still histories: softmax of the scores above.
inline double fixture_pi(int mode) {
  const double s[5] = {1.2, -0.5 / 0.9, -0.5 / 0.9, -0.05 / 0.08, -0.05 / 0.08};
  double z = 0;
  for (double v : s) z += std::exp(v);
  return std::exp(s[mode]) / z;
}

// Hand-derived per-sample values (see the header comment).
inline constexpr double kMeanT2 = 17.0625 / 6.0;  // mean of 0.75 t^2 over t = 0.5..3
inline constexpr double kAccelAdeB = 13.1875 / 6.0;  // mean |0.75 t^2 - 1|

}  // namespace trajfuse::test
