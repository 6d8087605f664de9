#pragma once
// The ego's scripted speed (scenario key ego.speed_profile, docs/scenarios.md):
// an open-loop plan of phases, each ramping from the previous target to a new
// one at a drawn rate, then holding it for a drawn time. Followers queued
// behind the ego cannot know the next phase from its past, so their next
// seconds depend on its future: the data for the ego-future ablation
// (docs/baselines.md, "The ego future").
#include <cstdint>
#include <string>
#include <vector>

#include "sim/rng.hpp"
#include "scenario/scenario.hpp"
#include "sim/session.hpp"

namespace trajfuse::sim {

// The plan as a pure function of time (no SUMO): tests check it directly.
class EgoSpeedPlan {
 public:
  struct Phase {
    double begin = 0.0;     // s since the plan started
    double from = 0.0;      // m/s at begin
    double to = 0.0;        // m/s target
    double rate = 0.0;      // m/s^2, > 0
    double ramp_end = 0.0;  // s: the target is reached
    double end = 0.0;       // s: the next phase begins
  };

  // Drawn from `seed` alone: the same seed gives the same phases.
  EgoSpeedPlan(const EgoSpeedProfile& profile, std::uint64_t seed);

  // Starts the plan at speed v0 (m/s); later calls do nothing.
  void start(double v0);
  // Planned speed (m/s) `t` s after the start (from 0 m/s if never started).
  // Phases are drawn as `t` reaches them and kept, so `t` may go back.
  double speed_at(double t);
  bool started() const { return !phases_.empty(); }
  const std::vector<Phase>& phases() const { return phases_; }

 private:
  void add_phase(double begin, double from);

  EgoSpeedProfile profile_;
  Rng rng_;
  std::vector<Phase> phases_;
};

// Drives the ego through libsumo: once it is on the road, every step sets
// its speed to the plan (speed mode 27: SUMO's safe speed still holds, so
// it never runs into a vehicle ahead, but it may brake beyond its type's
// comfortable decel); stops when the ego leaves or teleports.
class EgoSpeedDriver {
 public:
  EgoSpeedDriver(const Scenario& s, std::uint64_t seed);
  // Call after every step with the time reached and SUMO's step length.
  void update(const SumoSession& session, std::int64_t t_ms, std::int64_t step_ms);
  // Phases begun so far (for the manifest's stressor counts).
  std::size_t phases() const { return plan_.phases().size(); }
  bool active() const { return enabled_; }

 private:
  bool enabled_ = false;
  std::string id_;
  EgoSpeedPlan plan_;
  enum class State { kWaiting, kDriving, kDone } state_ = State::kWaiting;
  std::int64_t start_ms_ = 0;
};

}  // namespace trajfuse::sim
