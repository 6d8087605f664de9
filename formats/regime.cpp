#include "formats/regime.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "predictor/errors.hpp"
#include "predictor/math.hpp"

namespace trajfuse {

namespace {
// Heading of the last segment of `pts` at least `min_step` long.
std::optional<double> last_heading(HistoryView pts, double min_step) {
  for (std::size_t i = pts.size(); i-- > 1;) {
    const Point2 d = pts[i] - pts[i - 1];
    if (d.norm() >= min_step) return std::atan2(d.y(), d.x());
  }
  return std::nullopt;
}
}  // namespace

Regime label_regime(HistoryView history, HistoryView future, double dt, const RegimeConfig& c) {
  const std::size_t h = history.size(), t = future.size();
  if (h < 2 || t < 2) throw InputError("regime labelling needs 2 history and 2 future points");
  const double v_now = (history[h - 1] - history[h - 2]).norm() / dt;
  const double v_end = (future[t - 1] - future[t - 2]).norm() / dt;
  if (v_now < c.stationary_speed && v_end < c.stationary_speed) return Regime::kStationary;

  // psi_end looks at q_{H-1}, Y_1..Y_T: the future continued from "now".
  std::array<Point2, kMaxSteps + 1> path;
  std::size_t n = 0;
  path[n++] = history[h - 1];
  for (std::size_t i = 0; i < t && n < path.size(); ++i) path[n++] = future[i];
  const auto psi_now = last_heading(history, c.min_heading_step);
  const auto psi_end = last_heading(HistoryView(path.data(), n), c.min_heading_step);
  const double dpsi = (psi_now && psi_end) ? wrap_angle(*psi_end - *psi_now) : 0.0;
  if (std::abs(dpsi) >= c.turn_threshold) return dpsi > 0 ? Regime::kLeft : Regime::kRight;

  const double accel = (v_end - v_now) / (static_cast<double>(t) * dt);
  if (accel >= c.accel_threshold) return Regime::kAccel;
  if (accel <= -c.accel_threshold) return Regime::kDecel;
  return Regime::kCv;
}

std::string_view regime_name(Regime r) { return kRegimeNames[static_cast<int>(r)]; }

Regime regime_from_name(std::string_view name) {
  for (int i = 0; i < kNumRegimes; ++i) {
    if (kRegimeNames[i] == name) return static_cast<Regime>(i);
  }
  throw InputError("unknown regime '" + std::string(name) + "'");
}

}  // namespace trajfuse
