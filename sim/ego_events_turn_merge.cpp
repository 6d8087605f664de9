// Four scripted conflicts of sim/ego_event_script.hpp (docs/scenarios.md
// "Scripted conflicts", docs/stress.md): a car running its red light across
// the ego's path (red_light_runner), a car turning across the ego's path at
// a junction (turn_across), a car pulling out across the ego's path from
// standstill (pull_out with a route) and an accelerating merger from an
// on-ramp (ramp_merge). Only what is their own; the phases, holds and
// release are the driver's (sim/ego_events.cpp).
#include <libsumo/libsumo.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "formats/time_ms.hpp"
#include "sim/lane_graph.hpp"
#include "sim/stressors.hpp"

namespace trajfuse::sim::ego_script {

namespace {

using libsumo::Vehicle;

// m/s^2 a turner slows at from the street's speed to its turning speed:
// a gentle braking, so that the slowing is in its history before the turn.
constexpr double kTurnApproachDecel = 2.0;
// A red-light runner holds its speed this long, well past the junction.
constexpr std::int64_t kRunnerHoldMs = 15000;
// A turner or merger is released to SUMO at the latest this long after it was added.
constexpr std::int64_t kTurnMergeHoldMs = 15000;
// A merger is scripted this long after its drift into the ego's lane ended.
constexpr std::int64_t kMergeChangeHoldMs = 5000;
// Speed mode of a merger: safe speed and max deceleration kept, its type's
// acceleration limit lifted (kSpeedModeNoAccelLimit), as for pull_out.
constexpr int kMergerSpeedMode = kSpeedModeNoAccelLimit;

// The ego's time to the end of its lane, or < 0 where it is not a fair guess
// (on a junction, or slower than half its lane's speed).
double ego_time_to_lane_end(const std::string& ego, double max_distance, double* distance) {
  const std::string lane = Vehicle::getLaneID(ego);
  if (is_internal_lane(lane)) return -1.0;
  const double d = libsumo::Lane::getLength(lane) - Vehicle::getLanePosition(ego);
  const double v = Vehicle::getSpeed(ego);
  if (d > max_distance || v < 0.5 * libsumo::Lane::getMaxSpeed(lane)) return -1.0;
  *distance = d;
  return d / v;
}

// The trigger of the cars that cross the ego's path at a junction (turn_across,
// pull_out across): the ego within `max_distance` of its lane's end at a fair
// speed (ego_time_to_lane_end) and with the way, i.e. green or no signal (a
// crossing car is scripted to take a way it owes). Its time to the lane's end,
// or < 0 while not triggered.
double ego_time_to_crossing(const std::string& ego, double max_distance, double* distance) {
  const double t = ego_time_to_lane_end(ego, max_distance, distance);
  if (t < 0.0) return t;
  const auto tls = Vehicle::getNextTLS(ego);
  if (!tls.empty() && tls.front().state != 'G' && tls.front().state != 'g') return -1.0;
  return t;
}

// Whether the ego's lane ends at the junction the crossing car's approach
// leads into (the lane ends meet there).
bool ends_meet(const std::string& ego, const std::string& approach) {
  const auto ego_end = libsumo::Lane::getShape(Vehicle::getLaneID(ego)).value.back();
  const auto other_end = libsumo::Lane::getShape(approach).value.back();
  return std::hypot(ego_end.x - other_end.x, ego_end.y - other_end.y) <= 30.0;
}

// Where the ego's path and a crossing car's path meet: both continue the last
// segment of their lane straight across the junction. Returns false unless
// the lines cross ahead of both lane ends within 40 m; else the distances
// from each lane's end to the crossing point.
bool crossing_point(const std::string& ego_lane, const std::string& other_lane, double* d_ego, double* d_other) {
  const auto a = libsumo::Lane::getShape(ego_lane).value;
  const auto b = libsumo::Lane::getShape(other_lane).value;
  if (a.size() < 2 || b.size() < 2) return false;
  const auto& a1 = a[a.size() - 2];
  const auto& a2 = a.back();
  const auto& b1 = b[b.size() - 2];
  const auto& b2 = b.back();
  const double la = std::hypot(a2.x - a1.x, a2.y - a1.y), lb = std::hypot(b2.x - b1.x, b2.y - b1.y);
  if (la <= 0.0 || lb <= 0.0) return false;
  const double ax = (a2.x - a1.x) / la, ay = (a2.y - a1.y) / la, bx = (b2.x - b1.x) / lb, by = (b2.y - b1.y) / lb;
  const double det = ax * (-by) - ay * (-bx);
  if (std::fabs(det) < 0.2) return false;  // (nearly) parallel: not a crossing
  const double rx = b2.x - a2.x, ry = b2.y - a2.y;
  const double s = (rx * (-by) - ry * (-bx)) / det;  // along the ego's direction
  const double u = (ax * ry - ay * rx) / det;        // along the other's direction
  if (s < 0.0 || u < 0.0 || s > 40.0 || u > 40.0) return false;
  *d_ego = s;
  *d_other = u;
  return true;
}

// m behind its stop line (the end of its approach) a pull-out stands.
constexpr double kPullAcrossStandBack = 0.5;

// The drift of a ramp merger from the acceleration lane's centre (0) to the
// ego's lane centre (1) over its duration, u = elapsed / duration in [0, 1]:
// a constant lateral acceleration over the first half, the same deceleration
// over the second (2u^2, then 1 - 2(1-u)^2). Its lateral speed and heading
// build up linearly for half the drift (a constant yaw rate, what the EKF's
// turn modes extrapolate) and its centre crosses the lane line at u = 1/2.
// (A minimum-jerk profile, whose yaw rate starts at zero, was measured too
// and separated nothing: docs/stress.md "ramp_merge".) Returns the fraction
// and (via dfdu) its slope.
double drift_fraction(double u, double* dfdu) {
  u = std::clamp(u, 0.0, 1.0);
  if (u < 0.5) {
    *dfdu = 4.0 * u;
    return 2.0 * u * u;
  }
  *dfdu = 4.0 * (1.0 - u);
  return 1.0 - 2.0 * (1.0 - u) * (1.0 - u);
}

// m travelled in `dt` s from speed v0 accelerating at a up to vmax.
double ramp_distance(double v0, double a, double vmax, double dt) {
  if (dt <= 0.0) return 0.0;
  if (a <= 0.0 || v0 >= vmax) return v0 * dt;
  const double t_cap = (vmax - v0) / a;
  if (dt <= t_cap) return v0 * dt + 0.5 * a * dt * dt;
  return v0 * t_cap + 0.5 * a * t_cap * t_cap + vmax * (dt - t_cap);
}

// A straight lane's frame: its start, unit direction and left normal.
struct LaneFrame {
  double x0 = 0, y0 = 0, dx = 1, dy = 0;
  double along(double x, double y) const { return (x - x0) * dx + (y - y0) * dy; }
  double left(double x, double y) const { return -(x - x0) * dy + (y - y0) * dx; }
};
LaneFrame lane_frame(const std::string& lane) {
  const auto sh = libsumo::Lane::getShape(lane).value;
  LaneFrame f;
  f.x0 = sh.front().x;
  f.y0 = sh.front().y;
  const double l = std::hypot(sh.back().x - sh.front().x, sh.back().y - sh.front().y);
  if (l > 0.0) {
    f.dx = (sh.back().x - sh.front().x) / l;
    f.dy = (sh.back().y - sh.front().y) / l;
  }
  return f;
}

// A runner ignores red lights and right of way; one that accelerates
// (runner_accel) also its type's acceleration limit (bit 1 cleared).
int runner_speed_mode(const EgoEvent& ev) {
  return ev.runner_accel > 0.0 ? (kSpeedModeIgnoreRightOfWay & ~2) : kSpeedModeIgnoreRightOfWay;
}

// red_light_runner: once the ego, with green and at a fair speed
// (ego_time_to_lane_end), is `trigger_distance` m from the end of its lane
// at the junction the runner's approach (route[0]) leads into, the runner is
// added placed to reach the end of its approach `arrival_offset` s after the
// ego reaches the end of its lane, at `runner_speed` (default: the
// approach's limit); with `runner_accel` it reaches it at the same moment
// and speed accelerating at that rate from a lower one. It ignores red
// lights and right of way for kRunnerHoldMs.
Trigger runner_trigger(const Step& s, State& e, Insertion& in) {
  const EgoEvent& ev = e.event;
  double d_ego = 0.0;
  const double t_ego = ego_time_to_lane_end(s.ego, ev.trigger_distance, &d_ego);
  if (t_ego < 0.0) return Trigger::wait;
  const auto tls = Vehicle::getNextTLS(s.ego);
  if (tls.empty() || (tls.front().state != 'G' && tls.front().state != 'g')) return Trigger::wait;  // a red to run
  const std::string approach = ev.route.front() + "_0";
  if (!ends_meet(s.ego, approach)) return Trigger::wait;
  // Arrive at the end of the crossing approach when the ego reaches the end of its lane.
  const double length = libsumo::Lane::getLength(approach);
  const double v = ev.runner_speed > 0.0 ? ev.runner_speed : libsumo::Lane::getMaxSpeed(approach);
  const double arrive = t_ego + ev.arrival_offset;
  // With runner_accel it reaches v at the same moment, having accelerated from v0.
  const double v0 = ev.runner_accel > 0.0 ? std::max(0.0, v - ev.runner_accel * std::max(arrive, 0.0)) : v;
  const double t_acc = ev.runner_accel > 0.0 ? (v - v0) / ev.runner_accel : 0.0;
  const double travel = v0 * t_acc + 0.5 * ev.runner_accel * t_acc * t_acc + v * (arrive - t_acc);
  in.route = ev.route;
  in.pos = std::clamp(length - travel, 0.0, std::max(0.0, length - 1.0));
  in.speed = v0;
  e.speed = v;
  e.start_speed = v0;
  return Trigger::insert;
}

void runner_drive(const Step& s, State& e) {
  command_speed(e, std::min(e.speed, e.start_speed + e.event.runner_accel * s.ahead_s(e.phase_ms)));
}

// turn_across: triggered as a red-light runner (the ego with green,
// `trigger_distance` m from the end of its lane, and that lane ending at the
// junction the turner's approach leads into). The turner comes towards the
// ego on its approach (route[0]), slowing at kTurnApproachDecel from the
// street's speed to `turn_speed`, reaches the end of its approach
// `arrival_offset` s after the ego reaches the end of its lane and turns
// across the ego's lane along SUMO's internal lane, at `turn_speed`, ignoring
// the right of way it owes the ego; released once on the edge it turned
// into (past the ego's lane), or after kTurnMergeHoldMs. Its slowing and its
// yaw rate building up along the turn are in its history before it is in
// the ego's lane.
Trigger turn_across_trigger(const Step& s, State& e, Insertion& in) {
  const EgoEvent& ev = e.event;
  double d_ego = 0.0;
  // With a signal the ego must have green (the turner's green is then permissive: it owes the ego the way).
  const double t_ego = ego_time_to_crossing(s.ego, ev.trigger_distance, &d_ego);
  if (t_ego < 0.0) return Trigger::wait;
  const std::string approach = ev.route.front() + "_0";
  if (!ends_meet(s.ego, approach)) return Trigger::wait;
  const double length = libsumo::Lane::getLength(approach);
  const double arrive = std::max(0.0, t_ego + ev.arrival_offset);
  // Slowing from v0 (at most the street's speed) to turn_speed, reached at the end of the approach.
  const double v0 = std::min(libsumo::Lane::getMaxSpeed(approach), ev.turn_speed + kTurnApproachDecel * arrive);
  const double t_dec = std::max(0.0, (v0 - ev.turn_speed) / kTurnApproachDecel);
  const double travel = v0 * t_dec - 0.5 * kTurnApproachDecel * t_dec * t_dec + ev.turn_speed * (arrive - t_dec);
  in.route = ev.route;
  in.pos = std::clamp(length - travel, 0.0, std::max(0.0, length - 1.0));
  in.speed = std::max(0.0, v0);
  e.speed = ev.turn_speed;
  e.start_speed = std::max(ev.turn_speed, v0);
  return Trigger::insert;
}

void turn_across_drive(const Step& s, State& e) {
  command_speed(e, std::max(e.speed, e.start_speed - kTurnApproachDecel * s.ahead_s(e.phase_ms)));
}

// pull_out with a route (pulling out across): triggered as a turner, a car
// is added standing at the stop line of `route[0]` (a side street crossing
// the ego's), and starts from standstill at `pull_accel` (up to its
// approach's limit) at the moment that brings its front to the ego's path
// (the crossing of both lanes' last segments) `arrival_offset` s after the
// ego's front would reach it at its trigger-time speed: it moves for t_a =
// sqrt(2 d / a) s before the conflict (d = its distance to the ego's path),
// ignoring its red light and right of way. The gentler `a`, the longer its
// accelerating approach is in its history before the conflict; constant
// velocity, extrapolating its current speed a t, expects it at the ego's
// path tau^2 / (2 t) s later than it comes, tau s before it does
// (docs/stress.md "pull_out"). Released as a turner.
Trigger pull_across_trigger(const Step& s, State& e, Insertion& in) {
  const EgoEvent& ev = e.event;
  double d_ego = 0.0;
  if (ego_time_to_crossing(s.ego, ev.trigger_distance, &d_ego) < 0.0) return Trigger::wait;
  const std::string approach = ev.route.front() + "_0";
  double to_path_ego = 0.0, to_path = 0.0;
  if (!crossing_point(Vehicle::getLaneID(s.ego), approach, &to_path_ego, &to_path)) return Trigger::wait;
  const double meet = (d_ego + to_path_ego) / Vehicle::getSpeed(s.ego) + ev.arrival_offset;
  const double t_a = std::sqrt(2.0 * (to_path + kPullAcrossStandBack) / ev.pull_accel);
  const double start = std::max(0.0, meet - t_a);  // s from now it starts to move
  in.route = ev.route;
  in.pos = std::max(0.0, libsumo::Lane::getLength(approach) - kPullAcrossStandBack);
  in.speed = 0.0;
  e.speed = libsumo::Lane::getMaxSpeed(approach);
  e.start_speed = 0.0;
  e.target_ms = s.t_ms + static_cast<std::int64_t>(std::llround(start * 1000.0));
  return Trigger::insert;
}

void pull_across_drive(const Step& s, State& e) {
  const double moving = s.ahead_s(e.target_ms);
  command_speed(e, moving <= 0.0 ? 0.0 : std::min(e.speed, e.event.pull_accel * moving));
}

// ramp_merge: once the ego is `trigger_distance` m from the end of its lane
// and its next edge is route[1] (the edge with the acceleration lane, lane
// 0), a car is added on the ramp (route[0]) accelerating at `merge_accel`,
// placed to reach the end of the ramp at `merge_speed` `arrival_offset` s
// after the ego reaches the end of its lane; it keeps accelerating (up to the
// main road's limit). When it is on the acceleration lane its drift into the
// ego's lane is scheduled once, from the ego's speed then (no history-based
// predictor can have reacted to the car yet, and the drift itself is open
// loop, so every variant meets the same merger; the oracle's fixed point
// was exact on the measured runs, docs/stress.md): its centre is to cross
// the lane line when its rear is `gap` m ahead of an ego that keeps that
// speed, after half of the drift's `lane_change_duration` s. The drift is
// scripted (moveToXY every step, drift_fraction): its lateral speed and
// heading build up over the first half, so the larger `gap`, the more of it
// is in its history at the last moment the ego can still brake for it.
// Then it keeps accelerating in the ego's lane for kMergeChangeHoldMs
// before SUMO takes over (docs/stress.md "ramp_merge").
Trigger ramp_merge_trigger(const Step& s, State& e, Insertion& in) {
  const EgoEvent& ev = e.event;
  double d_ego = 0.0;
  const double t_ego = ego_time_to_lane_end(s.ego, ev.trigger_distance, &d_ego);
  if (t_ego < 0.0) return Trigger::wait;
  const auto route = Vehicle::getRoute(s.ego);
  const int at = Vehicle::getRouteIndex(s.ego);
  if (at < 0 || at + 1 >= static_cast<int>(route.size()) || route[at + 1] != ev.route[1]) return Trigger::wait;
  const std::string ramp = ev.route.front() + "_0";
  const double length = libsumo::Lane::getLength(ramp);
  const double arrive = std::max(0.0, t_ego + ev.arrival_offset);
  const double v0 = std::max(0.0, ev.merge_speed - ev.merge_accel * arrive);
  const double t_acc = (ev.merge_speed - v0) / ev.merge_accel;  // from v0 to merge_speed
  const double travel = v0 * t_acc + 0.5 * ev.merge_accel * t_acc * t_acc + ev.merge_speed * (arrive - t_acc);
  in.route = ev.route;
  in.pos = std::clamp(length - travel, 0.0, std::max(0.0, length - 1.0));
  in.speed = v0;
  e.speed = libsumo::Lane::getMaxSpeed(ev.route[1] + "_1");  // the main road's limit
  e.start_speed = v0;
  e.target_lane = 1;
  return Trigger::insert;
}

// A merger's scripted speed at time t (ms): merge_accel from its departure, up to the limit.
double merger_speed(const State& e, std::int64_t t) {
  return std::min(e.speed, e.start_speed + e.event.merge_accel * static_cast<double>(t - e.phase_ms) / 1000.0);
}

// When the merger (on the acceleration lane now) begins its drift: its rear
// is to be `gap` m ahead of the ego's front, the ego keeping its speed now,
// half the drift after it begins. Both speeds are the scripted ones (the
// merger's: merge_accel up to the limit), stepped on the simulation's grid.
void schedule_ramp_drift(const Step& st, State& e) {
  const EgoEvent& ev = e.event;
  const LaneFrame f = lane_frame(ev.route[1] + "_0");
  const auto pe = Vehicle::getPosition(st.ego);
  const double s_ego = f.along(pe.x, pe.y), v_ego = Vehicle::getSpeed(st.ego);
  const double s_m = Vehicle::getLanePosition(e.id), len = Vehicle::getLength(e.id);
  const double dt = static_cast<double>(st.step_ms) / 1000.0;
  const double v_m = merger_speed(e, st.t_ms);
  std::int64_t k = 0;
  for (; k < 600; ++k) {  // 60 s at 0.1 s steps: the ego catches up long before
    const double t = static_cast<double>(k) * dt;
    if (s_m + ramp_distance(v_m, ev.merge_accel, e.speed, t) - len - (s_ego + v_ego * t) <= ev.gap) break;
  }
  const std::int64_t half = to_ms(0.5 * ev.lane_change_duration);
  e.target_ms = std::max(st.t_ms + st.step_ms, st.t_ms + k * st.step_ms - half);
  e.drift_scheduled = true;
}

// Places the drifting merger for time `t` (ms; the coming step): drift_s plus
// what it has travelled since the drift began, drift_fraction of the way from
// the acceleration lane's centre to the ego's lane's, heading along its
// motion. Returns true once the drift is complete (it is in the ego's lane).
bool move_ramp_drift(State& e, std::int64_t t) {
  const EgoEvent& ev = e.event;
  const LaneFrame f0 = lane_frame(ev.route[1] + "_0");
  const LaneFrame f1 = lane_frame(ev.route[1] + "_" + std::to_string(e.target_lane));
  const double width = f0.left(f1.x0, f1.y0);  // between the two lane centres
  const double el = static_cast<double>(t - e.target_ms) / 1000.0;
  const double v0 = merger_speed(e, e.target_ms);
  const double v = std::min(e.speed, v0 + ev.merge_accel * el);
  const double s = e.drift_s + ramp_distance(v0, ev.merge_accel, e.speed, el);
  double dfdu = 0.0;
  const double frac = drift_fraction(el / ev.lane_change_duration, &dfdu);
  const double lat = width * frac, v_lat = width * dfdu / ev.lane_change_duration;
  const double x = f0.x0 + s * f0.dx - lat * f0.dy, y = f0.y0 + s * f0.dy + lat * f0.dx;
  const double heading = std::atan2(f0.dy, f0.dx) + std::atan2(v_lat, std::max(v, 0.1));
  const double compass = 90.0 - heading * 180.0 / std::numbers::pi;
  const int lane = frac < 0.5 ? 0 : e.target_lane;
  // keepRoute 3: matched on its route's edges, and (bit 1) placed exactly
  // there, lateral offset included (without it a non-sublane SUMO puts it
  // on the lane's centre). Its speed as SUMO reports it is the scripted one.
  command_place(e, ev.route[1], lane, x, y, compass);
  command_speed(e, v);
  return el >= ev.lane_change_duration;
}

void ramp_merge_drive(const Step& s, State& e) {
  const EgoEvent& ev = e.event;
  const std::int64_t next = s.t_ms + s.step_ms;  // setSpeed and moveToXY command the coming step
  switch (e.phase) {
    case Phase::approaching:
      if (!e.drift_scheduled && Vehicle::getLaneID(e.id) == ev.route[1] + "_0") schedule_ramp_drift(s, e);
      if (e.drift_scheduled && next >= e.target_ms) {
        const double dt = static_cast<double>(s.step_ms) / 1000.0;
        const double v = merger_speed(e, s.t_ms);
        e.drift_s = Vehicle::getLanePosition(e.id) + ramp_distance(v, ev.merge_accel, e.speed, dt);
        e.target_ms = next;  // the drift's first position is the coming step's
        e.phase = Phase::cutting;
        move_ramp_drift(e, next);
        return;
      }
      command_speed(e, merger_speed(e, next));
      return;
    case Phase::cutting:  // the scripted drift
      if (move_ramp_drift(e, next)) {
        e.phase = Phase::running;
        command_speed(e, merger_speed(e, next));
      }
      return;
    case Phase::running:  // in the ego's lane, still accelerating
      command_speed(e, merger_speed(e, next));
      return;
    default:
      return;
  }
}

Modes ramp_merge_restore(const State& e) {
  switch (e.phase) {
    case Phase::approaching:
    case Phase::cutting:  // its drift is placed every step (moveToXY), its speed still set under this mode
    case Phase::running:  // in the ego's lane after its drift, still accelerating
      return {.lane_change = kLaneChangeModeNone, .speed = kMergerSpeedMode, .accel = e.event.merge_accel};
    default:
      return {};
  }
}

}  // namespace

const Script& red_light_runner_script() {
  static constexpr Script s{
      .what = "scripting a red-light runner across the ego's path",
      .count = "red_light_runner",
      .first = Phase::running,
      .give_up_ms = kNoHold,
      .leaves_on_route_exit = false,
      .trigger = runner_trigger,
      .departure = [](const EgoEvent& ev) { return Modes{.speed = runner_speed_mode(ev), .accel = ev.runner_accel}; },
      .drive = runner_drive,
      .hold_until = [](const State& e) { return e.phase_ms + kRunnerHoldMs; },
      // Its lifted acceleration limit too: loadState does not carry it (measured on pull_out across).
      .restore =
          [](const State& e) { return Modes{.speed = runner_speed_mode(e.event), .accel = e.event.runner_accel}; },
  };
  return s;
}

const Script& turn_across_script() {
  static constexpr Script s{
      .what = "scripting a car turning across the ego's path",
      .count = "turn_across",
      .first = Phase::running,
      .give_up_ms = kNoHold,
      .leaves_on_route_exit = true,
      .trigger = turn_across_trigger,
      .departure = [](const EgoEvent&) {
        return Modes{.lane_change = kLaneChangeModeNone, .speed = kSpeedModeIgnoreRightOfWay};
      },
      .drive = turn_across_drive,
      .hold_until = [](const State& e) { return e.phase_ms + kTurnMergeHoldMs; },
      // Every mode of its departure: loadState carries neither.
      .restore =
          [](const State&) { return Modes{.lane_change = kLaneChangeModeNone, .speed = kSpeedModeIgnoreRightOfWay}; },
  };
  return s;
}

// Pulling out across: right of way and red lights ignored, and its type's
// acceleration limit (bit 1 cleared; lifted to pull_accel).
constexpr int kPullAcrossSpeedMode = kSpeedModeIgnoreRightOfWay & ~2;

const Script& pull_across_script() {
  static constexpr Script s{
      .what = "scripting a car pulling out across the ego's path",
      .count = "pull_out",
      .first = Phase::running,
      .give_up_ms = kNoHold,
      .leaves_on_route_exit = true,
      .trigger = pull_across_trigger,
      .departure =
          [](const EgoEvent& ev) {
            return Modes{.lane_change = kLaneChangeModeNone, .speed = kPullAcrossSpeedMode, .accel = ev.pull_accel};
          },
      .drive = pull_across_drive,
      .hold_until = [](const State& e) { return e.target_ms + kTurnMergeHoldMs; },  // from when it starts to move
      .restore =
          [](const State& e) {
            return Modes{.lane_change = kLaneChangeModeNone, .speed = kPullAcrossSpeedMode, .accel = e.event.pull_accel};
          },
  };
  return s;
}

const Script& ramp_merge_script() {
  static constexpr Script s{
      .what = "scripting a merger from the on-ramp",
      .count = "ramp_merge",
      .first = Phase::approaching,
      .give_up_ms = kTurnMergeHoldMs,
      .leaves_on_route_exit = false,
      .trigger = ramp_merge_trigger,
      .departure =
          [](const EgoEvent& ev) {
            return Modes{.lane_change = kLaneChangeModeNone, .speed = kMergerSpeedMode, .accel = ev.merge_accel};
          },
      .drive = ramp_merge_drive,
      .hold_until =
          [](const State& e) {
            // kMergeChangeHoldMs after its drift (begun at target_ms) ended
            return e.phase == Phase::running
                       ? e.target_ms + to_ms(e.event.lane_change_duration) + kMergeChangeHoldMs
                       : kNoHold;
          },
      .restore = ramp_merge_restore,
  };
  return s;
}

}  // namespace trajfuse::sim::ego_script
