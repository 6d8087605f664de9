#include "sim/ego_speed_profile.hpp"

#include <libsumo/libsumo.h>

#include <algorithm>
#include <cmath>

#include "sim/stressors.hpp"

namespace trajfuse::sim {

namespace {

// Its own stream: the profile does not shift the stressors' draws.
std::uint64_t plan_seed(std::uint64_t seed) { return mix64(seed ^ fnv1a64("ego_speed_profile")); }

bool contains(const std::vector<std::string>& ids, const std::string& id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

}  // namespace

EgoSpeedPlan::EgoSpeedPlan(const EgoSpeedProfile& profile, std::uint64_t seed)
    : profile_(profile), rng_(plan_seed(seed)) {}

void EgoSpeedPlan::start(double v0) {
  if (!started()) add_phase(0.0, std::max(0.0, v0));
}

void EgoSpeedPlan::add_phase(double begin, double from) {
  Phase p;
  p.begin = begin;
  p.from = from;
  // Always five draws a phase, so the sequence is easy to reproduce.
  const bool stop = rng_.uniform() < profile_.stop_share;
  const double target = rng_.uniform(profile_.speed.lo, profile_.speed.hi);
  const double accel = rng_.uniform(profile_.accel.lo, profile_.accel.hi);
  const double decel = rng_.uniform(profile_.decel.lo, profile_.decel.hi);
  const double hold = rng_.uniform(profile_.hold.lo, profile_.hold.hi);
  p.to = stop ? 0.0 : target;
  p.rate = p.to >= p.from ? accel : decel;
  p.ramp_end = p.begin + std::abs(p.to - p.from) / p.rate;
  p.end = p.ramp_end + hold;
  phases_.push_back(p);
}

double EgoSpeedPlan::speed_at(double t) {
  if (!started()) start(0.0);
  while (phases_.back().end <= t) add_phase(phases_.back().end, phases_.back().to);
  // The first phase that ends after t.
  auto it = std::upper_bound(phases_.begin(), phases_.end(), t,
                             [](double x, const Phase& p) { return x < p.end; });
  if (it == phases_.end()) it = std::prev(phases_.end());
  const Phase& p = *it;
  if (t <= p.begin) return p.from;
  if (t >= p.ramp_end) return p.to;
  const double dv = p.rate * (t - p.begin);
  return p.to >= p.from ? p.from + dv : p.from - dv;
}

EgoSpeedDriver::EgoSpeedDriver(const Scenario& s, std::uint64_t seed)
    : plan_(s.ego && s.ego->speed_profile ? *s.ego->speed_profile : EgoSpeedProfile{}, seed) {
  if (!s.ego || !s.ego->speed_profile) return;
  enabled_ = true;
  id_ = s.ego->id;
}

void EgoSpeedDriver::update(const SumoSession& session, std::int64_t t_ms, std::int64_t step_ms) {
  using libsumo::Simulation;
  using libsumo::Vehicle;
  if (!enabled_ || state_ == State::kDone) return;
  if (state_ == State::kWaiting) {
    const bool departed =
        session.call("", "listing departures", [&] { return contains(Simulation::getDepartedIDList(), id_); });
    if (!departed) return;
    state_ = State::kDriving;
    start_ms_ = t_ms;
    session.call(id_, "scripting the ego's speed", [&] {
      plan_.start(Vehicle::getSpeed(id_));
      Vehicle::setSpeedMode(id_, kSpeedModeNoDecelLimit);
    });
  }
  const bool gone = session.call(id_, "checking the ego is on the road", [&] {
    return contains(Simulation::getArrivedIDList(), id_) || contains(Simulation::getStartingTeleportIDList(), id_);
  });
  if (gone) {
    state_ = State::kDone;
    return;
  }
  // setSpeed commands the coming step, so aim at t + step.
  const double v = plan_.speed_at(static_cast<double>(t_ms + step_ms - start_ms_) / 1000.0);
  session.call(id_, "scripting the ego's speed", [&] { Vehicle::setSpeed(id_, v); });
}

}  // namespace trajfuse::sim
