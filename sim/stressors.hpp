#pragma once
// Stressors applied through libsumo while the scenario runs (docs/scenarios.md):
// hard braking, acceleration bursts, forced cut-ins and right-of-way
// violations as random events, plus driver parameters for vehicles of an
// existing SUMO scenario. Events start at Poisson times (rate per
// vehicle-hour), pick their vehicle and magnitudes with the scenario seed,
// and hand control back to SUMO when they end.
#include <cstdint>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_set>
#include <vector>

#include "sim/ego_event_script.hpp"
#include "sim/rng.hpp"
#include "scenario/scenario.hpp"
#include "sim/session.hpp"

namespace trajfuse::sim {

// SUMO speed modes (bit 0 safe speed, 1 max accel, 2 max decel, 3 right of
// way, 4 red lights, 5 set = ignore right of way inside junctions).
inline constexpr int kSpeedModeDefault = 31;
inline constexpr int kSpeedModeNoDecelLimit = 27;   // hard braking beyond the vType's decel
inline constexpr int kSpeedModeNoAccelLimit = 29;   // bursts beyond the vType's accel
inline constexpr int kSpeedModeIgnoreRightOfWay = 39;
// Lane-change mode with bits 8-9 = 1: a TraCI lane change avoids immediate
// collisions but ignores the safe gaps of others (the cut-in).
inline constexpr int kLaneChangeModeCutIn = 0b010101010101;
// No lane changes of its own while a script drives the vehicle.
inline constexpr int kLaneChangeModeNone = 0;

// libsumo's Vehicle::add takes the depart position and speed as text: mm and
// mm/s are finer than any script needs, and the text stays short.
inline std::string sumo_number(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}
// Vehicle::getNeighbors modes (bit 0: 0 = left, 1 = right; bit 1: 0 = followers).
inline constexpr int kNeighborsLeftFollowers = 0;
inline constexpr int kNeighborsRightFollowers = 1;

class StressorEngine {
 public:
  // `vehicle_params_at_runtime`: set driver imperfection and assertive
  // lane-change parameters on each departing vehicle (existing scenarios;
  // built-in families carry them in their vehicle types instead).
  StressorEngine(const Stressors& stressors, std::uint64_t seed, bool vehicle_params_at_runtime);

  // Vehicles that entered the network in the last step.
  void on_departed(const SumoSession& session, const std::vector<std::string>& departed);
  // Vehicles that left the road (arrived or teleporting): their events end.
  void on_removed(const std::vector<std::string>& removed);
  // Advances running events and starts new ones; call after every step
  // while stressors are active. `vehicles_on_road` is the current count.
  void on_step(const SumoSession& session, std::int64_t t_ms, std::size_t vehicles_on_road);

  // A vehicle no event may pick (the ego).
  void exclude(const std::string& vehicle) { excluded_ = vehicle; }

  // Events started per kind, for the manifest.
  nlohmann::ordered_json counts_json() const;

 private:
  enum Kind { kHardBraking = 0, kBurst, kCutIn, kRightOfWay, kNumKinds };
  struct Event {
    Kind kind;
    std::string vehicle;
    std::int64_t start_ms = 0;
    std::int64_t end_ms = 0;
    double v0 = 0.0;    // speed at the start
    double rate = 0.0;  // m/s^2: deceleration (braking) or acceleration (burst)
    int saved_mode = 0; // speed or lane-change mode to restore
  };

  bool try_start(const SumoSession& session, Kind kind, const std::string& vehicle, std::int64_t t_ms);
  void advance(const SumoSession& session, Event& e, std::int64_t t_ms, std::int64_t step_ms);
  void finish(const SumoSession& session, const Event& e);

  Stressors st_;
  std::uint64_t seed_;
  bool runtime_params_;
  Rng rng_;
  std::vector<Event> active_;
  std::unordered_set<std::string> busy_;
  std::array<std::size_t, kNumKinds> started_{};
  std::size_t adjusted_ = 0;
  std::string excluded_;
};

// Scripted events aimed at the ego (`stressors.ego_events`, closed loop):
// the intruders are added by the harness, named "<ego>_conflict_<i>", and
// are driven through libsumo until their event ends; then SUMO takes over.
// A plain value (copyable), so that a look-ahead can run a copy.
class EgoEventEngine {
 public:
  EgoEventEngine(std::vector<EgoEvent> events, std::string ego, std::string vehicle_type);

  // Vehicles that entered the network in the last step.
  void on_departed(const std::vector<std::string>& departed);
  // Vehicles that left (arrived, teleported, removed after a collision).
  void on_removed(const std::vector<std::string>& removed);
  // After every step. `ego_depart_ms` = when the ego entered (< 0: not yet),
  // `ego_present` = it is on the road now.
  void on_step(const SumoSession& session, std::int64_t t_ms, std::int64_t ego_depart_ms, bool ego_present);
  // Re-issues the speed and lane-change modes of the running events (after
  // libsumo loadState, which restores vehicles but not their TraCI modes).
  void reapply(const SumoSession& session) const;

  // {"cut_in": started, "red_light_runner": started, "skipped": n}, plus
  // "pull_out", "turn_across", "ramp_merge": started where the scenario has one
  nlohmann::ordered_json counts_json() const;
  bool empty() const { return events_.empty(); }

 private:
  using State = ego_script::State;
  // The one phase driver of every kind (sim/ego_events.cpp).
  void advance(const SumoSession& session, State& e, const ego_script::Step& step);
  void insert(State& e, const ego_script::Step& step);
  void release(const SumoSession& session, State& e) const;

  std::vector<State> events_;
  std::string ego_, type_;
  std::map<std::string, std::size_t> started_;  // by ego_script::Script::count
  std::size_t skipped_ = 0;
  std::size_t started(const char* count) const;
};

}  // namespace trajfuse::sim
