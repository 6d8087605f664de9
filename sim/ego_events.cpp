// The scripted conflicts aimed at the ego (`stressors.ego_events`,
// sim/stressors.hpp EgoEventEngine; docs/scenarios.md "Scripted conflicts"):
// cut-ins with one- or two-stage braking, cars pulling out from standstill,
// red-light runners. Apart from the random stressors (stressors.cpp) because
// each kind is a small state machine of its own.
#include <libsumo/libsumo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "formats/time_ms.hpp"
#include "sim/lane_graph.hpp"
#include "sim/stressors.hpp"

namespace trajfuse::sim {

namespace {

using libsumo::Vehicle;

// SUMO's default lane-change mode (1621), restored when an intruder is released.
constexpr int kLaneChangeModeDefault = 0b011001010101;
// Give up on an intruder that never reached its cut-in gap.
constexpr std::int64_t kApproachTimeoutMs = 30000;
// m beyond the cut-in gap the ego's lane must be free for a free_approach cut-in.
constexpr double kCutInRoom = 30.0;
// A red-light runner holds its speed this long, well past the junction.
constexpr std::int64_t kRunnerHoldMs = 15000;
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

// A runner ignores red lights and right of way; one that accelerates
// (runner_accel) also its type's acceleration limit (bit 1 cleared).
int runner_speed_mode(const EgoEvent& ev) {
  return ev.runner_accel > 0.0 ? (kSpeedModeIgnoreRightOfWay & ~2) : kSpeedModeIgnoreRightOfWay;
}

// SUMO caps a TraCI speed change at the vehicle's own acceleration (2.6
// m/s^2 for the families' car) whatever the speed mode says (measured: a
// runner asked for 6 m/s^2 gained 2.6): raise this vehicle's own limit.
void lift_accel_limit(const std::string& id, double accel) {
  if (accel > Vehicle::getAccel(id)) Vehicle::setAccel(id, accel);
}

}  // namespace

EgoEventEngine::EgoEventEngine(std::vector<EgoEvent> events, std::string ego, std::string vehicle_type)
    : ego_(std::move(ego)), type_(vehicle_type.empty() ? "DEFAULT_VEHTYPE" : std::move(vehicle_type)) {
  for (std::size_t i = 0; i < events.size(); ++i) {
    State st;
    st.event = std::move(events[i]);
    st.id = ego_ + "_conflict_" + std::to_string(i);
    events_.push_back(std::move(st));
  }
}

void EgoEventEngine::on_departed(const std::vector<std::string>& departed) {
  for (State& e : events_) {
    if (e.phase != Phase::inserted) continue;
    if (std::find(departed.begin(), departed.end(), e.id) != departed.end()) {
      const bool crossing = e.event.kind == "red_light_runner" || e.event.kind == "turn_across" ||
                            (e.event.kind == "pull_out" && !e.event.route.empty());
      e.phase = crossing ? Phase::running : Phase::approaching;
      e.phase_ms = -1;  // set on the next step
    }
  }
}

void EgoEventEngine::on_removed(const std::vector<std::string>& removed) {
  for (State& e : events_) {
    if (e.phase == Phase::waiting || e.phase == Phase::done) continue;
    if (std::find(removed.begin(), removed.end(), e.id) != removed.end()) e.phase = Phase::done;
  }
}

void EgoEventEngine::release(const SumoSession& session, State& e) const {
  session.call(e.id, "ending a scripted ego event", [&] {
    Vehicle::setSpeed(e.id, -1.0);
    Vehicle::setSpeedMode(e.id, kSpeedModeDefault);
    Vehicle::setLaneChangeMode(e.id, kLaneChangeModeDefault);
  });
  e.phase = Phase::done;
}

void EgoEventEngine::reapply(const SumoSession& session) const {
  for (const State& e : events_) {
    session.call(e.id, "restoring a scripted ego event", [&] {
      switch (e.phase) {
        case Phase::approaching:
          Vehicle::setLaneChangeMode(e.id, kLaneChangeModeNone);
          if (e.event.kind == "pull_out" || e.event.kind == "ramp_merge") {
            Vehicle::setSpeedMode(e.id, kSpeedModeNoAccelLimit);
          }
          break;
        case Phase::cutting:
          if (e.event.kind == "ramp_merge") {  // its drift is placed anew every step (moveToXY)
            Vehicle::setLaneChangeMode(e.id, kLaneChangeModeNone);
            break;
          }
          // The lane-change request lives in the vehicle's TraCI influencer,
          // which the state file does not carry: issue it again.
          Vehicle::setLaneChangeMode(e.id, kLaneChangeModeCutIn);
          Vehicle::changeLane(e.id, e.target_lane, e.event.lane_change_duration);
          if (e.event.kind == "pull_out" || e.event.kind == "ramp_merge") {
            Vehicle::setSpeedMode(e.id, kSpeedModeNoAccelLimit);
          }
          break;
        case Phase::braking:
          Vehicle::setLaneChangeMode(e.id, kLaneChangeModeNone);
          Vehicle::setSpeedMode(e.id, kSpeedModeNoDecelLimit);
          break;
        case Phase::running:
          if (e.event.kind == "ramp_merge") {  // in the ego's lane after its drift, still accelerating
            Vehicle::setLaneChangeMode(e.id, kLaneChangeModeNone);
            Vehicle::setSpeedMode(e.id, kSpeedModeNoAccelLimit);
          } else if (e.event.kind == "pull_out") {
            Vehicle::setSpeedMode(e.id, kSpeedModeIgnoreRightOfWay & ~2);  // pulling out across (accel limit lifted)
          } else {
            Vehicle::setSpeedMode(e.id, e.event.kind == "turn_across" ? kSpeedModeIgnoreRightOfWay
                                                                       : runner_speed_mode(e.event));
          }
          break;
        default:
          break;
      }
    });
  }
}

void EgoEventEngine::on_step(const SumoSession& session, std::int64_t t_ms, std::int64_t ego_depart_ms,
                             bool ego_present) {
  const std::int64_t step_ms = to_ms(session.step_length());
  for (State& e : events_) {
    if (e.phase == Phase::done) continue;
    if (e.phase == Phase::waiting) {
      if (!ego_present || ego_depart_ms < 0 || t_ms < ego_depart_ms + to_ms(e.event.at)) continue;
    }
    if (e.event.kind == "cut_in") {
      step_cut_in(session, e, t_ms, step_ms);
    } else if (e.event.kind == "pull_out" && !e.event.route.empty()) {
      step_pull_across(session, e, t_ms, step_ms);
    } else if (e.event.kind == "pull_out") {
      step_pull_out(session, e, t_ms, step_ms);
    } else if (e.event.kind == "turn_across") {
      step_turn_across(session, e, t_ms, step_ms);
    } else if (e.event.kind == "ramp_merge") {
      step_ramp_merge(session, e, t_ms, step_ms);
    } else {
      step_runner(session, e, t_ms, step_ms);
    }
  }
}

void EgoEventEngine::step_cut_in(const SumoSession& session, State& e, std::int64_t t_ms, std::int64_t step_ms) {
  const EgoEvent& ev = e.event;
  session.call(e.id, "scripting a cut-in in front of the ego", [&] {
    switch (e.phase) {
      case Phase::waiting: {
        const std::string lane = Vehicle::getLaneID(ego_);
        if (is_internal_lane(lane)) return;
        const std::string edge = Vehicle::getRoadID(ego_);
        const int lanes = libsumo::Edge::getLaneNumber(edge);
        const int index = Vehicle::getLaneIndex(ego_);
        const int first = ev.side == "left" ? index + 1 : index - 1;
        const int second = ev.side == "left" ? index - 1 : index + 1;
        const auto exists = [&](int l) { return l >= 0 && l < lanes; };
        if (!exists(first) && !exists(second)) {  // a one-lane road: nowhere to come from
          ++skipped_;
          e.phase = Phase::done;
          return;
        }
        int from = exists(first) ? first : second;
        if (ev.free_approach) {  // wait until nothing stands in the intruder's way (EgoEvent::free_approach)
          const double p_ego = Vehicle::getLanePosition(ego_);
          if (!lane_clear(lane, p_ego + 0.1, p_ego + ev.gap + kCutInRoom, ego_)) return;
          const auto free = [&](int l) {
            return exists(l) && approach_free(edge + "_" + std::to_string(l), ev, p_ego, Vehicle::getSpeed(ego_));
          };
          from = free(first) ? first : (free(second) ? second : -1);
          if (from < 0) return;
        }
        const auto route = Vehicle::getRoute(ego_);
        const int at = Vehicle::getRouteIndex(ego_);
        const std::vector<std::string> rest(route.begin() + std::max(at, 0), route.end());
        libsumo::Route::add(e.id + "_route", rest);
        const double pos = std::max(0.0, Vehicle::getLanePosition(ego_) - ev.behind);
        const double v = Vehicle::getSpeed(ego_) + ev.speed_delta;
        Vehicle::add(e.id, e.id + "_route", type_, "now", std::to_string(from), sumo_number(pos),
                     sumo_number(std::max(0.0, v)));
        e.target_lane = index;
        e.phase = Phase::inserted;
        e.phase_ms = t_ms;
        ++started_cut_ins_;
        return;
      }
      case Phase::inserted:
        return;  // waits for its departure (on_departed)
      case Phase::approaching: {
        if (e.phase_ms < 0) {
          e.phase_ms = t_ms;
          Vehicle::setLaneChangeMode(e.id, kLaneChangeModeNone);
        }
        const double v_ego = Vehicle::getSpeed(ego_);
        Vehicle::setSpeed(e.id, v_ego + ev.speed_delta);
        if (Vehicle::getRoadID(e.id) == Vehicle::getRoadID(ego_) && !is_internal_lane(Vehicle::getLaneID(ego_))) {
          const double gap = Vehicle::getLanePosition(e.id) - Vehicle::getLength(e.id) - Vehicle::getLanePosition(ego_);
          if (gap >= ev.gap) {
            e.target_lane = Vehicle::getLaneIndex(ego_);
            e.speed = std::max(0.0, v_ego + ev.cut_speed_delta);
            Vehicle::setLaneChangeMode(e.id, kLaneChangeModeCutIn);
            Vehicle::changeLane(e.id, e.target_lane, ev.lane_change_duration);
            Vehicle::setSpeed(e.id, e.speed);
            e.phase = Phase::cutting;
            e.phase_ms = t_ms;
            return;
          }
        }
        if (t_ms - e.phase_ms > kApproachTimeoutMs) release(session, e);
        return;
      }
      case Phase::cutting: {
        if (ev.brake_decel > 0 && t_ms >= e.phase_ms + to_ms(ev.brake_delay)) {
          e.speed = Vehicle::getSpeed(e.id);
          Vehicle::setSpeedMode(e.id, kSpeedModeNoDecelLimit);
          Vehicle::setLaneChangeMode(e.id, kLaneChangeModeNone);
          e.phase = Phase::braking;
          e.phase_ms = t_ms;
          const double first = ev.pre_brake_decel > 0.0 ? ev.pre_brake_decel : ev.brake_decel;
          Vehicle::setSpeed(e.id, std::max(0.0, e.speed - first * static_cast<double>(step_ms) / 1000.0));
          return;
        }
        if (ev.brake_decel <= 0 && t_ms >= e.phase_ms + to_ms(ev.lane_change_duration + ev.brake_duration)) {
          release(session, e);
          return;
        }
        Vehicle::setSpeed(e.id, e.speed);
        return;
      }
      case Phase::braking: {
        const bool two_stage = ev.pre_brake_decel > 0.0;
        const double pre = two_stage ? ev.pre_brake_duration : 0.0;
        if (t_ms >= e.phase_ms + to_ms(pre + ev.brake_duration)) {
          release(session, e);
          return;
        }
        // setSpeed commands the coming step, so aim at t + step.
        const double elapsed = static_cast<double>(t_ms + step_ms - e.phase_ms) / 1000.0;
        if (!two_stage) {
          Vehicle::setSpeed(e.id, std::max(0.0, e.speed - ev.brake_decel * elapsed));
        } else if (elapsed <= pre) {
          Vehicle::setSpeed(e.id, std::max(0.0, e.speed - ev.pre_brake_decel * elapsed));
        } else {
          Vehicle::setSpeed(e.id, std::max(0.0, e.speed - ev.pre_brake_decel * pre - ev.brake_decel * (elapsed - pre)));
        }
        return;
      }
      default:
        return;
    }
  });
}

void EgoEventEngine::step_runner(const SumoSession& session, State& e, std::int64_t t_ms, std::int64_t step_ms) {
  const EgoEvent& ev = e.event;
  session.call(e.id, "scripting a red-light runner across the ego's path", [&] {
    switch (e.phase) {
      case Phase::waiting: {
        const std::string lane = Vehicle::getLaneID(ego_);
        if (is_internal_lane(lane)) return;
        const double d_ego = libsumo::Lane::getLength(lane) - Vehicle::getLanePosition(ego_);
        const auto tls = Vehicle::getNextTLS(ego_);
        const bool green = !tls.empty() && (tls.front().state == 'G' || tls.front().state == 'g');
        const double v_ego = Vehicle::getSpeed(ego_);
        // Moving at half its lane's speed at least, so that its arrival time is a fair guess.
        if (d_ego > ev.trigger_distance || !green || v_ego < 0.5 * libsumo::Lane::getMaxSpeed(lane)) return;
        // Only at the junction the crossing approach leads into (the lane ends meet there).
        const std::string approach = ev.route.front() + "_0";
        const auto ego_end = libsumo::Lane::getShape(lane).value.back();
        const auto runner_end = libsumo::Lane::getShape(approach).value.back();
        if (std::hypot(ego_end.x - runner_end.x, ego_end.y - runner_end.y) > 30.0) return;
        // Arrive at the end of the crossing approach when the ego reaches the end of its lane.
        const double length = libsumo::Lane::getLength(approach);
        const double v = ev.runner_speed > 0.0 ? ev.runner_speed : libsumo::Lane::getMaxSpeed(approach);
        const double arrive = d_ego / v_ego + ev.arrival_offset;
        // With runner_accel it reaches v at the same moment, having accelerated from v0.
        const double v0 = ev.runner_accel > 0.0 ? std::max(0.0, v - ev.runner_accel * std::max(arrive, 0.0)) : v;
        const double t_acc = ev.runner_accel > 0.0 ? (v - v0) / ev.runner_accel : 0.0;
        const double travel = v0 * t_acc + 0.5 * ev.runner_accel * t_acc * t_acc + v * (arrive - t_acc);
        const double pos = std::clamp(length - travel, 0.0, std::max(0.0, length - 1.0));
        libsumo::Route::add(e.id + "_route", ev.route);
        Vehicle::add(e.id, e.id + "_route", type_, "now", "0", sumo_number(pos), sumo_number(v0));
        e.speed = v;
        e.start_speed = v0;
        e.phase = Phase::inserted;
        e.phase_ms = t_ms;
        ++started_runners_;
        return;
      }
      case Phase::inserted:
        return;
      case Phase::running: {
        if (e.phase_ms < 0) {
          e.phase_ms = t_ms;
          Vehicle::setSpeedMode(e.id, runner_speed_mode(ev));
          if (ev.runner_accel > 0.0) lift_accel_limit(e.id, ev.runner_accel);
        }
        if (t_ms >= e.phase_ms + kRunnerHoldMs) {
          release(session, e);
          return;
        }
        // setSpeed commands the coming step, so aim at t + step.
        const double elapsed = static_cast<double>(t_ms + step_ms - e.phase_ms) / 1000.0;
        Vehicle::setSpeed(e.id, std::min(e.speed, e.start_speed + ev.runner_accel * elapsed));
        return;
      }
      default:
        return;
    }
  });
}

// pull_out: a car added standing in the lane beside the ego, `ahead` m ahead
// of it, accelerates at `pull_accel` along its lane (up to the lane's limit)
// and, once its rear is `gap` m ahead of the ego's front, changes into the
// ego's lane still accelerating; released to SUMO `kPullOutHoldMs` after the
// lane change began. The standstill and the acceleration are in its history
// before it enters the ego's lane (docs/scenarios.md).
void EgoEventEngine::step_pull_out(const SumoSession& session, State& e, std::int64_t t_ms, std::int64_t step_ms) {
  const EgoEvent& ev = e.event;
  session.call(e.id, "scripting a car pulling out in front of the ego", [&] {
    // setSpeed commands the coming step, so aim at t + step.
    const auto accelerate = [&] {
      const double elapsed = static_cast<double>(t_ms + step_ms - e.phase_ms) / 1000.0;
      Vehicle::setSpeed(e.id, std::min(e.speed, ev.pull_accel * elapsed));
    };
    switch (e.phase) {
      case Phase::waiting: {
        const std::string lane = Vehicle::getLaneID(ego_);
        if (is_internal_lane(lane)) return;
        const std::string edge = Vehicle::getRoadID(ego_);
        const int lanes = libsumo::Edge::getLaneNumber(edge);
        const int index = Vehicle::getLaneIndex(ego_);
        const int first = ev.side == "left" ? index + 1 : index - 1;
        const int second = ev.side == "left" ? index - 1 : index + 1;
        const auto exists = [&](int l) { return l >= 0 && l < lanes; };
        if (!exists(first) && !exists(second)) {  // a one-lane road: nowhere to pull out from
          ++skipped_;
          e.phase = Phase::done;
          return;
        }
        const int from = exists(first) ? first : second;
        const std::string from_lane = edge + "_" + std::to_string(from);
        const double pos = Vehicle::getLanePosition(ego_) + ev.ahead + libsumo::VehicleType::getLength(type_);
        if (pos > libsumo::Lane::getLength(from_lane) - 1.0) return;  // too near the edge's end: wait for the next
        const auto route = Vehicle::getRoute(ego_);
        const int at = Vehicle::getRouteIndex(ego_);
        const std::vector<std::string> rest(route.begin() + std::max(at, 0), route.end());
        libsumo::Route::add(e.id + "_route", rest);
        Vehicle::add(e.id, e.id + "_route", type_, "now", std::to_string(from), sumo_number(pos), "0");
        e.target_lane = index;
        e.speed = libsumo::Lane::getMaxSpeed(from_lane);  // the speed it accelerates to
        e.phase = Phase::inserted;
        e.phase_ms = t_ms;
        ++started_pull_outs_;
        return;
      }
      case Phase::inserted:
        return;  // waits for its departure (on_departed)
      case Phase::approaching: {
        if (e.phase_ms < 0) {  // departed: the acceleration starts now
          e.phase_ms = t_ms;
          Vehicle::setLaneChangeMode(e.id, kLaneChangeModeNone);
          Vehicle::setSpeedMode(e.id, kSpeedModeNoAccelLimit);
          lift_accel_limit(e.id, ev.pull_accel);
        }
        accelerate();
        if (Vehicle::getRoadID(e.id) == Vehicle::getRoadID(ego_) && !is_internal_lane(Vehicle::getLaneID(ego_))) {
          const double gap = Vehicle::getLanePosition(e.id) - Vehicle::getLength(e.id) - Vehicle::getLanePosition(ego_);
          if (gap <= ev.gap) {
            e.target_lane = Vehicle::getLaneIndex(ego_);
            Vehicle::setLaneChangeMode(e.id, kLaneChangeModeCutIn);
            Vehicle::changeLane(e.id, e.target_lane, ev.lane_change_duration);
            e.phase = Phase::cutting;
            e.target_ms = t_ms;
            return;
          }
        }
        if (t_ms - e.phase_ms > kApproachTimeoutMs) release(session, e);  // the ego never caught up
        return;
      }
      case Phase::cutting:
        if (t_ms >= e.target_ms + kPullOutHoldMs) {
          release(session, e);
          return;
        }
        accelerate();
        return;
      default:
        return;
    }
  });
}

nlohmann::ordered_json EgoEventEngine::counts_json() const {
  nlohmann::ordered_json j{{"cut_in", started_cut_ins_}, {"red_light_runner", started_runners_}, {"skipped", skipped_}};
  // Only where the scenario has one, so the metrics of the others read as before.
  const auto has = [&](const char* kind) {
    return std::any_of(events_.begin(), events_.end(), [&](const State& e) { return e.event.kind == kind; });
  };
  if (has("pull_out")) j["pull_out"] = started_pull_outs_;
  if (has("turn_across")) j["turn_across"] = started_turns_;
  if (has("ramp_merge")) j["ramp_merge"] = started_merges_;
  return j;
}

}  // namespace trajfuse::sim
