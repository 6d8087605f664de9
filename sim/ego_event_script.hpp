#pragma once
// The scripted conflicts aimed at the ego (EgoEventEngine, sim/stressors.hpp)
// as hooks over one phase driver. Every kind runs through the same phases:
// waiting for its trigger, inserted (added, not yet departed), then
// approaching / cutting / braking / running, done. The driver
// (sim/ego_events.cpp) owns what is the same for all of them: the
// sequencing, adding the car, timing a profile from its departure, the
// holds and the give-up, the release to SUMO and the modes after a
// loadState. A kind (a Script: sim/ego_events_beside.cpp,
// sim/ego_events_turn_merge.cpp) states only what is its own: its trigger
// and where it is added, its modes, how it moves in each phase and how long
// a phase holds.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace trajfuse::sim::ego_script {

enum class Phase { waiting, inserted, approaching, cutting, braking, running, done };

struct Script;

struct State {
  EgoEvent event;
  const Script* script = nullptr;  // its kind's hooks (script_for)
  std::string id;
  Phase phase = Phase::waiting;
  std::int64_t phase_ms = 0;  // when the phase began (< 0: departed, stamped on the next step)
  double speed = 0.0;         // m/s held (approach, cut) or at the start of braking
  int target_lane = 0;
  std::int64_t target_ms = 0;  // pull_out: when its lane change began (across: when it starts to move)
  double start_speed = 0.0;    // red_light_runner, turn_across, ramp_merge: m/s it is added at
  // ramp_merge: its drift into the ego's lane begins at target_ms (fixed
  // once it is on the acceleration lane), from drift_s m along that lane.
  double drift_s = 0.0;
  bool drift_scheduled = false;
  // What it was commanded for the coming step (command_speed, command_place),
  // which loadState drops as it drops the modes: the driver issues it again.
  double commanded_speed = -1.0;  // < 0: none
  struct Placement {
    std::string edge;
    int lane = 0;
    double x = 0.0, y = 0.0, angle = 0.0;
  };
  std::optional<Placement> placed;  // a moveToXY for the coming step only
};

// Vehicle::setSpeed, remembered (State::commanded_speed).
void command_speed(State& e, double v);
// Vehicle::moveToXY with keepRoute 3 (matched on its route's edges and
// placed exactly there, lateral offset included), remembered for the coming step.
void command_place(State& e, const std::string& edge, int lane, double x, double y, double angle);

// One step of the driver, as the hooks see it.
struct Step {
  const std::string& ego;
  const std::string& type;  // the intruders' vehicle type
  std::int64_t t_ms = 0;
  std::int64_t step_ms = 0;
  // s from `since` (ms) to the coming step: setSpeed commands the coming
  // step, so a scripted speed profile aims at t + step.
  double ahead_s(std::int64_t since) const { return static_cast<double>(t_ms + step_ms - since) / 1000.0; }
};

// Where and how fast the driver adds the intruder (a route "<id>_route" of
// `route`, then Vehicle::add at depart lane, position and speed).
struct Insertion {
  std::vector<std::string> route;
  int lane = 0;
  double pos = 0.0;
  double speed = 0.0;
};
// What a trigger says: not yet; add it now (Insertion filled); or it cannot
// happen here (counted as skipped, done).
enum class Trigger { wait, insert, skip };

// TraCI modes the driver issues, in this order; kLeave leaves one as it is.
inline constexpr int kLeave = -1;
struct Modes {
  int lane_change = kLeave;
  bool change_lane = false;  // (re)issue the lane change to target_lane over lane_change_duration
  int speed = kLeave;
  double accel = 0.0;  // > 0: the vehicle's acceleration limit raised to this (m/s^2)
};

inline constexpr std::int64_t kNoHold = std::numeric_limits<std::int64_t>::max();

struct Script {
  const char* what;   // what the error of a failing libsumo call says it was doing
  const char* count;  // its key in EgoEventEngine::counts_json
  // Its phase once departed: approaching (it closes in on the ego first) or
  // running (it crosses the ego's path at once).
  Phase first;
  // approaching: released when the approach has not ended after this long
  // (checked after the step's drive, so that an approach ending at that
  // very step still goes on).
  std::int64_t give_up_ms;
  // running: released once on route[1], i.e. past the ego's path.
  bool leaves_on_route_exit;
  // waiting: whether the ego is where the conflict can be staged, and where
  // to add the car (and the kind's own State fields).
  Trigger (*trigger)(const Step&, State&, Insertion&);
  // Issued on its first step after departure, when its profile's clock starts.
  Modes (*departure)(const EgoEvent&);
  // Its scripted motion in the phases after departure; may move it on to
  // its next phase (never to done: the driver releases it).
  void (*drive)(const Step&, State&);
  // When its current phase ends with its release (checked before the
  // step's drive); kNoHold: not by time.
  std::int64_t (*hold_until)(const State&);
  // Its modes in its current phase that libsumo loadState does not carry:
  // all of them (speed and lane-change modes, a lifted acceleration limit;
  // tests/closedloop/test_event_reload.cpp reads them back).
  Modes (*restore)(const State&);
};

// The kinds (docs/scenarios.md "Scripted conflicts"), and which one an event is.
const Script& cut_in_script();
const Script& pull_out_script();
const Script& pull_across_script();
const Script& red_light_runner_script();
const Script& turn_across_script();
const Script& ramp_merge_script();
const Script& script_for(const EgoEvent& event);

}  // namespace trajfuse::sim::ego_script
