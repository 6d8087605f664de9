#pragma once
// Small numeric helpers with the exact definitions of method.md ("Units").
#include <algorithm>
#include <cmath>
#include <numbers>

namespace trajfuse {

inline constexpr double kPi = std::numbers::pi;

// Maps an angle to [-pi, pi). The final guard catches the rounding case where
// a - 2 pi floor(...) lands exactly on +pi.
inline double wrap_angle(double a) {
  double w = a - 2.0 * kPi * std::floor((a + kPi) / (2.0 * kPi));
  if (w >= kPi) w -= 2.0 * kPi;
  if (w < -kPi) w += 2.0 * kPi;
  return w;
}

// clip(x, lo, hi) = min(max(x, lo), hi), as method.md defines it.
inline double clip(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

}  // namespace trajfuse
