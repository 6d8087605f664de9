// Two scripted conflicts of sim/ego_event_script.hpp whose car comes from the
// lane beside the ego and changes into its lane (docs/scenarios.md
// "Scripted conflicts"): cut-ins with one- or two-stage braking, and cars
// pulling out from standstill. Only what is their own; the phases, holds
// and release are the driver's (sim/ego_events.cpp).
#include <libsumo/libsumo.h>

#include <algorithm>
#include <optional>

#include "formats/time_ms.hpp"
#include "sim/lane_graph.hpp"
#include "sim/stressors.hpp"

namespace trajfuse::sim::ego_script {

namespace {

using libsumo::Vehicle;

// Give up on an intruder that never reached its cut-in gap.
constexpr std::int64_t kApproachTimeoutMs = 30000;
// m beyond the cut-in gap the ego's lane must be free for a free_approach cut-in.
constexpr double kCutInRoom = 30.0;
// A pull-out is scripted this long after its lane change began (the change and its settling).
constexpr std::int64_t kPullOutHoldMs = 5000;

// No vehicle but `except` with any part between `from` and `to` m along `lane`.
bool lane_clear(const std::string& lane, double from, double to, const std::string& except) {
  for (const auto& id : libsumo::Lane::getLastStepVehicleIDs(lane)) {
    if (id == except) continue;
    const double front = Vehicle::getLanePosition(id);
    if (front >= from && front - Vehicle::getLength(id) <= to) return false;
  }
  return true;
}

// Whether an intruder added `ev.behind` m behind the ego (front at `p_ego`,
// speed `v_ego`) on `lane` can reach its cut-in gap: nothing beside its
// insertion point, and nothing ahead it would catch up with before the cut-in
// (the approach takes about (behind + gap + two lengths) / speed_delta plus the
// lane change; kCutInRoom to spare).
bool approach_free(const std::string& lane, const EgoEvent& ev, double p_ego, double v_ego) {
  constexpr double kLength = 5.0;       // m, a car with its gap
  constexpr double kInsertRoom = 40.0;  // m free behind the insertion point
  const double v_i = v_ego + ev.speed_delta;
  const double t_approach =
      (ev.behind + ev.gap + 2 * kLength) / std::max(ev.speed_delta, 0.5) + ev.lane_change_duration + 2.0;
  const double insert = p_ego - ev.behind;  // the intruder's front
  for (const auto& id : libsumo::Lane::getLastStepVehicleIDs(lane)) {
    const double front = Vehicle::getLanePosition(id);
    const double rear = front - Vehicle::getLength(id);
    // SUMO delays an insertion that leaves a follower too little room, and
    // the intruder then enters later, behind whatever passed: keep 40 m.
    if (front < insert - kInsertRoom) continue;
    if (rear - insert < 1.5 * v_i) return false;  // SUMO inserts only with a safe headway to the leader
    const double closing = v_i - Vehicle::getSpeed(id);
    if (closing > 0 && rear - insert < closing * t_approach + ev.gap + kCutInRoom) return false;
  }
  return true;
}

// The lanes beside the ego on its edge: `side`'s first, the other one second.
struct LanesBeside {
  std::string edge;
  int index = 0, first = 0, second = 0, lanes = 0;
  bool exists(int l) const { return l >= 0 && l < lanes; }
  // The lane the car comes from: `side`'s where there is one, else the
  // other; -1 on a one-lane road (nowhere to come from).
  int from() const { return exists(first) ? first : (exists(second) ? second : -1); }
};
LanesBeside lanes_beside(const std::string& ego, const std::string& side) {
  LanesBeside b;
  b.edge = Vehicle::getRoadID(ego);
  b.lanes = libsumo::Edge::getLaneNumber(b.edge);
  b.index = Vehicle::getLaneIndex(ego);
  b.first = side == "left" ? b.index + 1 : b.index - 1;
  b.second = side == "left" ? b.index - 1 : b.index + 1;
  return b;
}

// The ego's route from its current edge on: the car beside it follows it.
std::vector<std::string> ego_route_ahead(const std::string& ego) {
  const auto route = Vehicle::getRoute(ego);
  const int at = Vehicle::getRouteIndex(ego);
  return {route.begin() + std::max(at, 0), route.end()};
}

// m from the ego's front to the car's rear while both are on one edge (the
// ego not on a junction); none otherwise.
std::optional<double> gap_ahead_of_ego(const std::string& ego, const std::string& id) {
  if (Vehicle::getRoadID(id) != Vehicle::getRoadID(ego) || is_internal_lane(Vehicle::getLaneID(ego))) return {};
  return Vehicle::getLanePosition(id) - Vehicle::getLength(id) - Vehicle::getLanePosition(ego);
}

// The car beside the ego begins its change into the ego's lane.
void change_into_ego_lane(const std::string& ego, State& e) {
  e.target_lane = Vehicle::getLaneIndex(ego);
  Vehicle::setLaneChangeMode(e.id, kLaneChangeModeCutIn);
  Vehicle::changeLane(e.id, e.target_lane, e.event.lane_change_duration);
  e.phase = Phase::cutting;
}

// cut_in: an intruder added `behind` m behind the ego in the lane beside
// it, `speed_delta` faster; once its rear is `gap` m ahead of the ego it
// changes into the ego's lane at the ego's speed plus `cut_speed_delta`,
// and `brake_delay` s later brakes in one or two stages.
Trigger cut_in_trigger(const Step& s, State& e, Insertion& in) {
  const EgoEvent& ev = e.event;
  const std::string lane = Vehicle::getLaneID(s.ego);
  if (is_internal_lane(lane)) return Trigger::wait;
  const LanesBeside b = lanes_beside(s.ego, ev.side);
  int from = b.from();
  if (from < 0) return Trigger::skip;
  if (ev.free_approach) {  // wait until nothing stands in the intruder's way (EgoEvent::free_approach)
    const double p_ego = Vehicle::getLanePosition(s.ego);
    if (!lane_clear(lane, p_ego + 0.1, p_ego + ev.gap + kCutInRoom, s.ego)) return Trigger::wait;
    const auto free = [&](int l) {
      return b.exists(l) && approach_free(b.edge + "_" + std::to_string(l), ev, p_ego, Vehicle::getSpeed(s.ego));
    };
    from = free(b.first) ? b.first : (free(b.second) ? b.second : -1);
    if (from < 0) return Trigger::wait;
  }
  in.route = ego_route_ahead(s.ego);
  in.lane = from;
  in.pos = std::max(0.0, Vehicle::getLanePosition(s.ego) - ev.behind);
  in.speed = std::max(0.0, Vehicle::getSpeed(s.ego) + ev.speed_delta);
  e.target_lane = b.index;
  return Trigger::insert;
}

void cut_in_drive(const Step& s, State& e) {
  const EgoEvent& ev = e.event;
  switch (e.phase) {
    case Phase::approaching: {
      const double v_ego = Vehicle::getSpeed(s.ego);
      command_speed(e, v_ego + ev.speed_delta);
      const std::optional<double> gap = gap_ahead_of_ego(s.ego, e.id);
      if (gap && *gap >= ev.gap) {
        e.speed = std::max(0.0, v_ego + ev.cut_speed_delta);
        change_into_ego_lane(s.ego, e);
        command_speed(e, e.speed);
        e.phase_ms = s.t_ms;
      }
      return;
    }
    case Phase::cutting: {
      if (ev.brake_decel > 0 && s.t_ms >= e.phase_ms + to_ms(ev.brake_delay)) {
        e.speed = Vehicle::getSpeed(e.id);
        Vehicle::setSpeedMode(e.id, kSpeedModeNoDecelLimit);
        Vehicle::setLaneChangeMode(e.id, kLaneChangeModeNone);
        e.phase = Phase::braking;
        e.phase_ms = s.t_ms;
        const double first = ev.pre_brake_decel > 0.0 ? ev.pre_brake_decel : ev.brake_decel;
        command_speed(e, std::max(0.0, e.speed - first * static_cast<double>(s.step_ms) / 1000.0));
        return;
      }
      command_speed(e, e.speed);
      return;
    }
    case Phase::braking: {
      const bool two_stage = ev.pre_brake_decel > 0.0;
      const double pre = two_stage ? ev.pre_brake_duration : 0.0;
      const double elapsed = s.ahead_s(e.phase_ms);
      if (!two_stage) {
        command_speed(e, std::max(0.0, e.speed - ev.brake_decel * elapsed));
      } else if (elapsed <= pre) {
        command_speed(e, std::max(0.0, e.speed - ev.pre_brake_decel * elapsed));
      } else {
        command_speed(e, std::max(0.0, e.speed - ev.pre_brake_decel * pre - ev.brake_decel * (elapsed - pre)));
      }
      return;
    }
    default:
      return;
  }
}

std::int64_t cut_in_hold(const State& e) {
  const EgoEvent& ev = e.event;
  switch (e.phase) {
    case Phase::cutting:  // without braking: released once the change and brake_duration are over
      return ev.brake_decel <= 0 ? e.phase_ms + to_ms(ev.lane_change_duration + ev.brake_duration) : kNoHold;
    case Phase::braking:
      return e.phase_ms + to_ms((ev.pre_brake_decel > 0.0 ? ev.pre_brake_duration : 0.0) + ev.brake_duration);
    default:
      return kNoHold;
  }
}

Modes cut_in_restore(const State& e) {
  switch (e.phase) {
    case Phase::approaching:
      return {.lane_change = kLaneChangeModeNone};
    case Phase::cutting:
      // The lane-change request lives in the vehicle's TraCI influencer,
      // which the state file does not carry: issue it again.
      return {.lane_change = kLaneChangeModeCutIn, .change_lane = true};
    case Phase::braking:
      return {.lane_change = kLaneChangeModeNone, .speed = kSpeedModeNoDecelLimit};
    default:
      return {};
  }
}

// pull_out: a car added standing in the lane beside the ego, `ahead` m ahead
// of it, accelerates at `pull_accel` along its lane (up to the lane's limit)
// and, once its rear is `gap` m ahead of the ego's front, changes into the
// ego's lane still accelerating; released to SUMO `kPullOutHoldMs` after the
// lane change began. The standstill and the acceleration are in its history
// before it enters the ego's lane (docs/scenarios.md).
Trigger pull_out_trigger(const Step& s, State& e, Insertion& in) {
  const EgoEvent& ev = e.event;
  if (is_internal_lane(Vehicle::getLaneID(s.ego))) return Trigger::wait;
  const LanesBeside b = lanes_beside(s.ego, ev.side);
  const int from = b.from();
  if (from < 0) return Trigger::skip;
  const std::string from_lane = b.edge + "_" + std::to_string(from);
  const double pos = Vehicle::getLanePosition(s.ego) + ev.ahead + libsumo::VehicleType::getLength(s.type);
  // Too near the edge's end: wait for the next.
  if (pos > libsumo::Lane::getLength(from_lane) - 1.0) return Trigger::wait;
  in.route = ego_route_ahead(s.ego);
  in.lane = from;
  in.pos = pos;
  in.speed = 0.0;
  e.target_lane = b.index;
  e.speed = libsumo::Lane::getMaxSpeed(from_lane);  // the speed it accelerates to
  return Trigger::insert;
}

void pull_out_drive(const Step& s, State& e) {
  const EgoEvent& ev = e.event;
  command_speed(e, std::min(e.speed, ev.pull_accel * s.ahead_s(e.phase_ms)));  // accelerating all along
  if (e.phase != Phase::approaching) return;
  const std::optional<double> gap = gap_ahead_of_ego(s.ego, e.id);
  if (gap && *gap <= ev.gap) {
    change_into_ego_lane(s.ego, e);
    e.target_ms = s.t_ms;
  }
}

std::int64_t pull_out_hold(const State& e) {
  return e.phase == Phase::cutting ? e.target_ms + kPullOutHoldMs : kNoHold;
}

Modes pull_out_restore(const State& e) {
  switch (e.phase) {
    // Its lifted acceleration limit too: loadState does not carry it (measured).
    case Phase::approaching:
      return {.lane_change = kLaneChangeModeNone, .speed = kSpeedModeNoAccelLimit, .accel = e.event.pull_accel};
    case Phase::cutting:  // the lane-change request again, as for cut_in
      return {.lane_change = kLaneChangeModeCutIn,
              .change_lane = true,
              .speed = kSpeedModeNoAccelLimit,
              .accel = e.event.pull_accel};
    default:
      return {};
  }
}

}  // namespace

const Script& cut_in_script() {
  static constexpr Script s{
      .what = "scripting a cut-in in front of the ego",
      .count = "cut_in",
      .first = Phase::approaching,
      .give_up_ms = kApproachTimeoutMs,
      .leaves_on_route_exit = false,
      .trigger = cut_in_trigger,
      .departure = [](const EgoEvent&) { return Modes{.lane_change = kLaneChangeModeNone}; },
      .drive = cut_in_drive,
      .hold_until = cut_in_hold,
      .restore = cut_in_restore,
  };
  return s;
}

const Script& pull_out_script() {
  static constexpr Script s{
      .what = "scripting a car pulling out in front of the ego",
      .count = "pull_out",
      .first = Phase::approaching,
      .give_up_ms = kApproachTimeoutMs,  // the ego never caught up
      .leaves_on_route_exit = false,
      .trigger = pull_out_trigger,
      .departure =
          [](const EgoEvent& ev) {
            return Modes{.lane_change = kLaneChangeModeNone, .speed = kSpeedModeNoAccelLimit, .accel = ev.pull_accel};
          },
      .drive = pull_out_drive,
      .hold_until = pull_out_hold,
      .restore = pull_out_restore,
  };
  return s;
}

}  // namespace trajfuse::sim::ego_script
