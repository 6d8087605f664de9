#include "predictor/observations.hpp"

#include <cmath>

#include "predictor/math.hpp"

namespace trajfuse {

void build_observations(HistoryView history, const PredictorConfig& c, Observations& out) {
  const int n = static_cast<int>(history.size());
  out.count = n;
  std::array<double, kMaxSteps> theta{};
  std::array<double, kMaxSteps> v{};
  std::array<bool, kMaxSteps> defined{};

  int first_defined = -1;
  for (int i = 1; i < n; ++i) {
    const Point2 d = history[i] - history[i - 1];
    const double len = d.norm();
    v[i] = clip(len / c.dt, 0.0, c.v_max);
    defined[i] = len >= c.min_heading_step;
    if (defined[i]) {
      theta[i] = wrap_angle(std::atan2(d.y(), d.x()));
      if (first_defined < 0) first_defined = i;
    }
  }
  // Fill rules: leading undefined take the first defined heading, later ones
  // carry the last defined one forward, and with none defined every heading is 0.
  double last = first_defined < 0 ? 0.0 : theta[first_defined];
  for (int i = 1; i < n; ++i) {
    if (defined[i]) {
      last = theta[i];
    } else {
      theta[i] = last;
    }
  }
  theta[0] = theta[1];
  v[0] = v[1];

  for (int i = 0; i < n; ++i) {
    out.z[i] = Observation(history[i].x(), history[i].y(), theta[i], v[i]);
    if (i == 0) {
      out.u[i] = Control::Zero();
    } else {
      const double a = clip((v[i] - v[i - 1]) / c.dt, c.a_min, c.a_max);
      const double omega = clip(wrap_angle(theta[i] - theta[i - 1]) / c.dt, -c.omega_max, c.omega_max);
      out.u[i] = Control(a, omega);
    }
  }
}

}  // namespace trajfuse
