#pragma once
// Every constant of method.md sections 1 to 5. The defaults below are the one
// place they are defined in code; configs/predictor.yaml states them again for
// users, and a test checks that the two agree.
#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "predictor/math.hpp"

namespace trajfuse {

struct PredictorConfig {
  // Section 1: sampling.
  double dt = 0.5;      // s, 2 Hz
  int history = 8;      // H, points q_0..q_{H-1}
  int horizon = 6;      // T, future points

  // Section 2: observations.
  double min_heading_step = 0.10;  // m
  double v_max = 40.0;             // m/s
  double a_min = -8.0;             // m/s^2
  double a_max = 4.0;              // m/s^2
  double omega_max = 1.0;          // rad/s

  // Section 4: EKF noise (diagonals over [px, py, theta, v]).
  std::array<double, 4> p0 = {10.0, 10.0, kPi, 5.0};
  std::array<double, 4> q = {0.25, 0.25, 0.0225, 1.0};
  std::array<double, 4> r = {1.0, 1.0, 0.0625, 2.25};

  // Section 5: representative controls and mode control bounds.
  int control_window = 3;
  double accel_min = 1.5;     // Accel: a = max(a_rep, accel_min)
  double decel_max = -2.0;    // Decel: a = min(a_rep, decel_max)
  double left_min = 0.18;     // Left: omega = max(omega_rep, left_min)
  double right_max = -0.18;   // Right: omega = min(omega_rep, right_max)

  // Section 5: mode scores.
  double a_thr = 0.5;
  double omega_thr = 0.05;
  double cv_bias = 1.2;
  double cv_a_scale = 1.0;
  double cv_omega_scale = 0.12;
  double long_a_scale = 0.9;
  double long_omega_scale = 0.18;
  double turn_omega_scale = 0.08;
  double turn_a_scale = 3.0;

  // Throws InputError naming the offending key when a value is out of range.
  void validate(const std::string& where) const;
};

// Reads configs/predictor.yaml's layout; unknown keys and wrong types are
// errors naming file, line and key path. Missing keys keep their defaults.
PredictorConfig load_predictor_config(const std::string& path);
PredictorConfig predictor_config_from_yaml(const std::string& text, const std::string& name);

// The resolved config in the YAML file's nesting, for manifests and hashing.
nlohmann::ordered_json predictor_config_to_json(const PredictorConfig& c);

}  // namespace trajfuse
