// The scripted conflicts aimed at the ego (`stressors.ego_events`,
// sim/stressors.hpp EgoEventEngine; docs/scenarios.md "Scripted conflicts"):
// the engine and the one phase driver all kinds run through
// (sim/ego_event_script.hpp). The kinds' own parts: sim/ego_events_beside.cpp
// (cut_in, pull_out from the lane beside the ego) and
// sim/ego_events_turn_merge.cpp (red_light_runner, turn_across, pull_out
// across, ramp_merge). Apart from the random stressors (stressors.cpp)
// because each kind is a small state machine of its own.
#include <libsumo/libsumo.h>

#include <algorithm>

#include "formats/time_ms.hpp"
#include "sim/stressors.hpp"

namespace trajfuse::sim {

namespace {

using libsumo::Vehicle;
using ego_script::Modes;
using ego_script::Phase;

// SUMO's default lane-change mode (1621), restored when an intruder is released.
constexpr int kLaneChangeModeDefault = 0b011001010101;

// SUMO caps a TraCI speed change at the vehicle's own acceleration (2.6
// m/s^2 for the families' car) whatever the speed mode says (measured: a
// runner asked for 6 m/s^2 gained 2.6): raise this vehicle's own limit.
// After a loadState (SUMO 1.15) the vehicle is back on its base type while
// the singular copy setAccel made ("<type>@<id>") is restored as a type of
// its own, so setAccel, which would make that copy again, fails ("could not
// add singular type"): the vehicle is put back on the copy instead.
void lift_accel_limit(const std::string& id, double accel) {
  if (accel <= Vehicle::getAccel(id)) return;
  const std::string copy = Vehicle::getTypeID(id) + "@" + id;
  const auto types = libsumo::VehicleType::getIDList();
  if (std::find(types.begin(), types.end(), copy) != types.end()) {
    Vehicle::setType(id, copy);
    if (accel <= Vehicle::getAccel(id)) return;
  }
  Vehicle::setAccel(id, accel);
}

void apply_modes(const ego_script::State& e, const Modes& m) {
  if (m.lane_change != ego_script::kLeave) Vehicle::setLaneChangeMode(e.id, m.lane_change);
  if (m.change_lane) Vehicle::changeLane(e.id, e.target_lane, e.event.lane_change_duration);
  if (m.speed != ego_script::kLeave) Vehicle::setSpeedMode(e.id, m.speed);
  if (m.accel > 0.0) lift_accel_limit(e.id, m.accel);
}

}  // namespace

void ego_script::command_speed(State& e, double v) {
  Vehicle::setSpeed(e.id, v);
  e.commanded_speed = v;
}

void ego_script::command_place(State& e, const std::string& edge, int lane, double x, double y, double angle) {
  Vehicle::moveToXY(e.id, edge, lane, x, y, angle, 3);
  e.placed = State::Placement{edge, lane, x, y, angle};
}

const ego_script::Script& ego_script::script_for(const EgoEvent& ev) {
  if (ev.kind == "cut_in") return cut_in_script();
  if (ev.kind == "pull_out") return ev.route.empty() ? pull_out_script() : pull_across_script();
  if (ev.kind == "turn_across") return turn_across_script();
  if (ev.kind == "ramp_merge") return ramp_merge_script();
  return red_light_runner_script();
}

EgoEventEngine::EgoEventEngine(std::vector<EgoEvent> events, std::string ego, std::string vehicle_type)
    : ego_(std::move(ego)), type_(vehicle_type.empty() ? "DEFAULT_VEHTYPE" : std::move(vehicle_type)) {
  for (std::size_t i = 0; i < events.size(); ++i) {
    State st;
    st.event = std::move(events[i]);
    st.script = &ego_script::script_for(st.event);
    st.id = ego_ + "_conflict_" + std::to_string(i);
    events_.push_back(std::move(st));
  }
}

void EgoEventEngine::on_departed(const std::vector<std::string>& departed) {
  for (State& e : events_) {
    if (e.phase != Phase::inserted) continue;
    if (std::find(departed.begin(), departed.end(), e.id) != departed.end()) {
      e.phase = e.script->first;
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
    // Before departure there is nothing of the script on the vehicle yet.
    if (e.phase == Phase::waiting || e.phase == Phase::inserted || e.phase == Phase::done) continue;
    session.call(e.id, "restoring a scripted ego event", [&] {
      apply_modes(e, e.script->restore(e));
      if (e.placed) Vehicle::moveToXY(e.id, e.placed->edge, e.placed->lane, e.placed->x, e.placed->y, e.placed->angle, 3);
      if (e.commanded_speed >= 0.0) Vehicle::setSpeed(e.id, e.commanded_speed);
    });
  }
}

void EgoEventEngine::on_step(const SumoSession& session, std::int64_t t_ms, std::int64_t ego_depart_ms,
                             bool ego_present) {
  const ego_script::Step step{ego_, type_, t_ms, to_ms(session.step_length())};
  for (State& e : events_) {
    if (e.phase == Phase::done) continue;
    if (e.phase == Phase::waiting) {
      if (!ego_present || ego_depart_ms < 0 || t_ms < ego_depart_ms + to_ms(e.event.at)) continue;
    }
    advance(session, e, step);
  }
}

// One step of one event, whatever its kind: the trigger while it waits,
// nothing until it has departed, then its clock, its release (past its route
// exit, at the end of its hold, or when its approach takes too long) and its
// kind's drive in between.
void EgoEventEngine::advance(const SumoSession& session, State& e, const ego_script::Step& step) {
  const ego_script::Script& k = *e.script;
  session.call(e.id, k.what, [&] {
    e.placed.reset();  // the last one was for the step just taken
    if (e.phase == Phase::waiting) {
      insert(e, step);
      return;
    }
    if (e.phase == Phase::inserted) return;  // waits for its departure (on_departed)
    if (e.phase_ms < 0) {  // departed: its profile is timed from now
      e.phase_ms = step.t_ms;
      apply_modes(e, k.departure(e.event));
    }
    const bool exited =
        k.leaves_on_route_exit && e.phase == Phase::running && Vehicle::getRoadID(e.id) == e.event.route[1];
    if (exited || step.t_ms >= k.hold_until(e)) {
      release(session, e);
      return;
    }
    const bool approaching = e.phase == Phase::approaching;
    k.drive(step, e);
    if (approaching && e.phase == Phase::approaching && step.t_ms - e.phase_ms > k.give_up_ms) release(session, e);
  });
}

void EgoEventEngine::insert(State& e, const ego_script::Step& step) {
  ego_script::Insertion in;
  switch (e.script->trigger(step, e, in)) {
    case ego_script::Trigger::wait:
      return;
    case ego_script::Trigger::skip:
      ++skipped_;
      e.phase = Phase::done;
      return;
    case ego_script::Trigger::insert:
      break;
  }
  libsumo::Route::add(e.id + "_route", in.route);
  Vehicle::add(e.id, e.id + "_route", type_, "now", std::to_string(in.lane), sumo_number(in.pos),
               sumo_number(in.speed));
  e.phase = Phase::inserted;
  e.phase_ms = step.t_ms;
  ++started_[e.script->count];
}

std::size_t EgoEventEngine::started(const char* count) const {
  const auto it = started_.find(count);
  return it == started_.end() ? 0 : it->second;
}

nlohmann::ordered_json EgoEventEngine::counts_json() const {
  nlohmann::ordered_json j{
      {"cut_in", started("cut_in")}, {"red_light_runner", started("red_light_runner")}, {"skipped", skipped_}};
  // Only where the scenario has one, so the metrics of the others read as before.
  const auto has = [&](const char* kind) {
    return std::any_of(events_.begin(), events_.end(), [&](const State& e) { return e.event.kind == kind; });
  };
  for (const char* kind : {"pull_out", "turn_across", "ramp_merge"}) {
    if (has(kind)) j[kind] = started(kind);
  }
  return j;
}

}  // namespace trajfuse::sim
