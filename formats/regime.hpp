#pragma once
// Motion regimes labelled from the truth (method.md section 9, "Per regime").
#include <array>
#include <string_view>

#include "predictor/types.hpp"

namespace trajfuse {

enum class Regime { kCv = 0, kAccel, kDecel, kLeft, kRight, kStationary };
inline constexpr int kNumRegimes = 6;
inline constexpr std::array<std::string_view, kNumRegimes> kRegimeNames = {
    "cv", "accel", "decel", "left", "right", "stationary"};

struct RegimeConfig {
  double stationary_speed = 0.5;  // m/s; both v_now and v_end below it
  double min_heading_step = 0.10; // m, as in the observation builder
  double turn_threshold = 0.26;   // rad of heading change over the horizon
  double accel_threshold = 0.5;   // m/s^2 of mean acceleration over the horizon
};

// history: q_0..q_{H-1} (H >= 2), future: Y_1..Y_T (T >= 2), dt the step.
Regime label_regime(HistoryView history, HistoryView future, double dt,
                    const RegimeConfig& config = {});

std::string_view regime_name(Regime r);
// Throws InputError on an unknown name.
Regime regime_from_name(std::string_view name);

}  // namespace trajfuse
