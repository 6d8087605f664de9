#include "closedloop/ego_controller.hpp"

#include <algorithm>
#include <cmath>

#include "predictor/errors.hpp"

namespace trajfuse::sim {

EgoPath::EgoPath(std::vector<Point2> points) : points_(std::move(points)) {
  arc_.reserve(points_.size());
  double s = 0.0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (i > 0) s += (points_[i] - points_[i - 1]).norm();
    arc_.push_back(s);
  }
}

Point2 EgoPath::at(double s, double* heading) const {
  if (points_.empty()) return Point2::Zero();
  if (points_.size() == 1) {
    if (heading) *heading = 0.0;
    return points_.front();
  }
  // The segment holding s (the first or last one outside the path).
  auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
  std::size_t i = it == arc_.begin() ? 1 : static_cast<std::size_t>(it - arc_.begin());
  i = std::min(i, points_.size() - 1);
  // Skip zero-length segments (lanes that join at the same point).
  while (i > 1 && arc_[i] - arc_[i - 1] <= 0.0) --i;
  const Point2 a = points_[i - 1], b = points_[i];
  const double len = arc_[i] - arc_[i - 1];
  const Point2 dir = len > 0 ? Point2((b - a) / len) : Point2(1.0, 0.0);
  if (heading) *heading = std::atan2(dir.y(), dir.x());
  if (s <= 0.0) return points_.front() + s * dir;
  return a + (s - arc_[i - 1]) * dir;
}

EgoController::EgoController(const PlannerConfig& planner, const WarningConfig& warnings, double tick,
                             double control_step)
    : p_(planner), w_(warnings), tick_(tick), control_step_(control_step) {
  steps_per_tick_ = static_cast<int>(std::llround(tick / control_step));
  if (steps_per_tick_ < 1 || std::abs(steps_per_tick_ * control_step - tick) > 1e-9) {
    throw InputError("ego controller: the tick must be a whole number of control steps");
  }
}

double EgoController::nominal_accel(double v, const EgoSituation& s, double travelled, bool* signal_stop) const {
  const double desired = p_.desired_speed > 0 ? p_.desired_speed : s.speed_limit;
  double a = std::clamp(p_.speed_gain * (desired - v), -p_.comfort_decel, p_.max_accel);
  bool stopping = false;
  if (s.signal.present) {
    const char st = s.signal.state;
    const double d = s.signal.distance - travelled - p_.stop_margin;
    const bool red = st == 'r' || st == 'R' || st == 'u';
    // A yellow is stopped for only when that is still comfortable (as drivers do).
    const bool yellow = (st == 'y' || st == 'Y') && v * v <= 2.0 * p_.comfort_decel * std::max(d, 0.0);
    if ((red || yellow) && s.signal.distance - travelled > -p_.signal_passed_margin) {
      double a_stop;
      if (d <= p_.stand_distance) {
        a_stop = -std::min(v / control_step_, p_.emergency_decel);  // at the line: stand
      } else {
        // Constant deceleration to stand at the line, once it is worth braking
        // for (a fraction of the comfortable deceleration), never beyond the emergency one.
        const double required = v * v / (2.0 * d);
        a_stop = required >= p_.signal_brake_fraction * p_.comfort_decel ? -std::min(required, p_.emergency_decel) : a;
      }
      if (a_stop < a) {
        a = a_stop;
        stopping = true;
      }
    }
  }
  if (signal_stop) *signal_stop = stopping;
  return a;
}

double EgoController::command_accel(const EgoSituation& s, double cap, bool* signal_stop) const {
  return std::min(cap, nominal_accel(s.speed, s, 0.0, signal_stop));
}

double EgoController::command_speed(double v, double accel) const { return std::max(0.0, v + accel * control_step_); }

std::vector<Point2> EgoController::plan(const EgoSituation& s, const EgoPath& path, double cap) const {
  std::vector<Point2> out;
  out.reserve(static_cast<std::size_t>(p_.horizon));
  double v = s.speed, travelled = 0.0;
  for (int k = 1; k <= p_.horizon; ++k) {
    for (int i = 0; i < steps_per_tick_; ++i) {
      const double a = std::min(cap, nominal_accel(v, s, travelled));
      v = command_speed(v, a);
      travelled += v * control_step_;  // SUMO's default (Euler) position update
    }
    if (path.empty()) {
      out.push_back(s.position + travelled * Point2(std::cos(s.heading), std::sin(s.heading)));
    } else {
      out.push_back(path.at(travelled));
    }
  }
  return out;
}

namespace {

// `now` and the tick steps with `n` points per tick, linearly between them.
std::vector<Point2> densify(const Point2& now, std::span<const Point2> steps, int n) {
  std::vector<Point2> out;
  out.reserve(steps.size() * static_cast<std::size_t>(n));
  Point2 from = now;
  for (const Point2& to : steps) {
    for (int j = 1; j <= n; ++j) out.push_back(from + (to - from) * (static_cast<double>(j) / n));
    from = to;
  }
  return out;
}

}  // namespace

int EgoController::first_conflict(const EgoSituation& s, const std::vector<Point2>& plan,
                                  std::span<const FootprintPath> others, int substeps) const {
  const std::vector<Point2> ego_steps = substeps > 1 ? densify(s.position, plan, substeps) : plan;
  const FootprintPath ego{s.position, s.heading, ego_steps, s.length, s.width};
  const Point2 forward(std::cos(s.heading), std::sin(s.heading));
  int first = 0;
  std::vector<Point2> dense;
  for (const FootprintPath& o : others) {
    if ((o.now - s.position).dot(forward) < -0.5 * s.length) continue;  // behind the ego
    FootprintPath other = o;
    other.steps = o.steps.first(std::min(o.steps.size(), plan.size()));
    if (substeps > 1) {
      dense = densify(o.now, other.steps, substeps);
      other.steps = dense;
    }
    const int j = first_conflict_step(ego, other, w_);
    const int k = (j + substeps - 1) / substeps;  // the tick step the sub-step belongs to
    if (k > 0 && (first == 0 || k < first)) first = k;
  }
  return first;
}

EgoDecision EgoController::decide(const EgoSituation& s, const EgoPath& path,
                                  std::span<const FootprintPath> others) const {
  EgoDecision d;
  d.nominal_accel = nominal_accel(s.speed, s, 0.0, &d.signal_stop);
  d.nominal_plan = plan(s, path, d.accel_cap);
  // The warning follows method.md 10 (the ticks); the plan search the finer check.
  d.conflict_step = first_conflict(s, d.nominal_plan, others, 1);
  d.warning = is_warning(d.conflict_step, tick_, w_);
  d.chosen_plan = d.nominal_plan;
  const int n = p_.check_substeps;
  const int nominal_step = n > 1 ? first_conflict(s, d.nominal_plan, others, n) : d.conflict_step;
  if (nominal_step > 0) {
    std::vector<double> caps;
    for (double a : p_.accel_set) {
      if (a < d.nominal_accel) caps.push_back(a);
    }
    caps.push_back(-p_.emergency_decel);
    std::sort(caps.begin(), caps.end(), std::greater<>());
    caps.erase(std::unique(caps.begin(), caps.end()), caps.end());
    int best_step = nominal_step;
    double best_cap = d.accel_cap;
    std::vector<Point2> best_plan = d.nominal_plan;
    for (double cap : caps) {
      std::vector<Point2> candidate = plan(s, path, cap);
      const int k = first_conflict(s, candidate, others, n);
      if (k == 0) {
        best_cap = cap;
        best_plan = std::move(candidate);
        best_step = 0;
        break;
      }
      if (k >= best_step) {  // ties: the harder braking
        best_step = k;
        best_cap = cap;
        best_plan = std::move(candidate);
      }
    }
    d.accel_cap = best_cap;
    d.chosen_plan = std::move(best_plan);
  }
  d.chosen_accel = std::min(d.accel_cap, d.nominal_accel);
  return d;
}

}  // namespace trajfuse::sim
