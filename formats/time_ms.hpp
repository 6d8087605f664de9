#pragma once
// Times inside the harness and the windows are whole milliseconds: SUMO's
// steps and the 2 Hz sample grid compare exactly as integers, never as sums
// of doubles. This is the one conversion from seconds.
#include <cmath>
#include <cstdint>

namespace trajfuse {

// A duration that is a whole number of milliseconds (up to rounding of its
// decimal text), so that to_ms loses nothing.
inline bool aligned_to_ms(double seconds) {
  const double ms = seconds * 1000.0;
  return std::isfinite(ms) && std::abs(ms - std::round(ms)) <= 1e-6;
}

inline std::int64_t to_ms(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * 1000.0)); }

}  // namespace trajfuse
