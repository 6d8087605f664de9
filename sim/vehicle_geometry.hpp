#pragma once
// SUMO's vehicle conventions -> trajfuse's (docs/architecture.md: world frame,
// radians counter-clockwise from +x, positions of the vehicle's centre).
#include "predictor/math.hpp"
#include "predictor/types.hpp"

namespace trajfuse::sim {

// SUMO angles are compass degrees: 0 = north (+y), growing clockwise, so
// east (+x) is 90. Heading = pi/2 - angle, wrapped to [-pi, pi).
inline double compass_to_heading(double degrees) { return wrap_angle(kPi / 2.0 - degrees * kPi / 180.0); }

// SUMO reports the front bumper; the centre is half a length behind it
// along the heading.
inline Point2 centre_from_front(const Point2& front, double heading, double length) {
  return front - 0.5 * length * Point2(std::cos(heading), std::sin(heading));
}

}  // namespace trajfuse::sim
