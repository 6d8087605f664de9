#include "sim/stressors.hpp"

#include <libsumo/libsumo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "formats/time_ms.hpp"

namespace trajfuse::sim {

namespace {

using libsumo::Vehicle;

constexpr const char* kKindNames[] = {"hard_braking", "acceleration_bursts", "cut_ins",
                                      "right_of_way_violations"};
// Random vehicles tried per event before giving up on it for this step.
constexpr int kPicksPerEvent = 8;

bool internal_lane(const std::string& lane) { return !lane.empty() && lane.front() == ':'; }

}  // namespace

StressorEngine::StressorEngine(const Stressors& stressors, std::uint64_t seed, bool vehicle_params_at_runtime)
    : st_(stressors), seed_(seed), runtime_params_(vehicle_params_at_runtime), rng_(mix64(seed ^ 0x5354524553534f52ULL)) {}

void StressorEngine::on_departed(const SumoSession& session, const std::vector<std::string>& departed) {
  if (!runtime_params_) return;
  const auto& d = st_.drivers;
  const auto& lc = st_.assertive_lane_changes;
  for (const auto& id : departed) {
    session.call(id, "setting driver parameters", [&] {
      if (d.sigma) Vehicle::setImperfection(id, *d.sigma);
      if (d.tau) Vehicle::setTau(id, *d.tau);
      if (lc.share > 0 && stable_unit(seed_, "assertive_lane_changes", id) < lc.share) {
        Vehicle::setParameter(id, "laneChangeModel.lcAssertive", std::to_string(lc.lc_assertive));
        Vehicle::setParameter(id, "laneChangeModel.lcSpeedGain", std::to_string(lc.lc_speed_gain));
        Vehicle::setParameter(id, "laneChangeModel.lcCooperative", std::to_string(lc.lc_cooperative));
        // lcImpatience cannot be changed on a running vehicle (SUMO 1.15, LC2013): vType only.
        Vehicle::setMinGap(id, lc.min_gap);
      }
    });
    if (d.sigma || d.tau || lc.share > 0) ++adjusted_;
  }
}

void StressorEngine::on_removed(const std::vector<std::string>& removed) {
  if (active_.empty() || removed.empty()) return;
  for (const auto& id : removed) {
    if (!busy_.erase(id)) continue;
    active_.erase(std::remove_if(active_.begin(), active_.end(), [&](const Event& e) { return e.vehicle == id; }),
                  active_.end());
  }
}

bool StressorEngine::try_start(const SumoSession& session, Kind kind, const std::string& id, std::int64_t t_ms) {
  Event e{kind, id, t_ms, t_ms, 0.0, 0.0, 0};
  return session.call(id, "starting a stressor event", [&]() -> bool {
    const double v = Vehicle::getSpeed(id);
    const std::string lane = Vehicle::getLaneID(id);
    e.v0 = v;
    switch (kind) {
      case kHardBraking: {
        const auto& p = st_.hard_braking;
        if (v < p.min_speed) return false;
        e.rate = rng_.uniform(p.decel.lo, p.decel.hi);
        e.end_ms = t_ms + to_ms(rng_.uniform(p.duration.lo, p.duration.hi));
        e.saved_mode = Vehicle::getSpeedMode(id);
        Vehicle::setSpeedMode(id, kSpeedModeNoDecelLimit);
        break;
      }
      case kBurst: {
        const auto& p = st_.acceleration_bursts;
        const auto leader = Vehicle::getLeader(id, p.min_gap_ahead);
        if (!leader.first.empty() && leader.second < p.min_gap_ahead) return false;
        e.rate = rng_.uniform(p.accel.lo, p.accel.hi);
        e.end_ms = t_ms + to_ms(rng_.uniform(p.duration.lo, p.duration.hi));
        e.saved_mode = Vehicle::getSpeedMode(id);
        Vehicle::setSpeedMode(id, kSpeedModeNoAccelLimit);
        break;
      }
      case kCutIn: {
        const auto& p = st_.cut_ins;
        if (v < p.min_speed || internal_lane(lane)) return false;
        const int lanes = libsumo::Edge::getLaneNumber(Vehicle::getRoadID(id));
        const int index = Vehicle::getLaneIndex(id);
        // Try both sides, in an order drawn from the seed.
        const int first = rng_.uniform() < 0.5 ? 1 : -1;
        int target = -1;
        for (int side : {first, -first}) {
          const int t = index + side;
          if (t < 0 || t >= lanes) continue;
          // getNeighbors mode: bit 0 clear = left, set = right; bit 1 clear = followers.
          for (const auto& [other, gap] : Vehicle::getNeighbors(id, side > 0 ? kNeighborsLeftFollowers : kNeighborsRightFollowers)) {
            if (gap >= p.gap_behind.lo && gap <= p.gap_behind.hi) target = t;
          }
          if (target >= 0) break;
        }
        if (target < 0) return false;
        e.end_ms = t_ms + to_ms(p.duration);
        e.saved_mode = Vehicle::getLaneChangeMode(id);
        Vehicle::setLaneChangeMode(id, kLaneChangeModeCutIn);
        Vehicle::changeLane(id, target, p.duration);
        break;
      }
      case kRightOfWay: {
        const auto& p = st_.right_of_way_violations;
        if (internal_lane(lane) || v < 1.0) return false;
        if (libsumo::Lane::getLinks(lane).empty()) return false;  // no junction ahead
        if (libsumo::Lane::getLength(lane) - Vehicle::getLanePosition(id) > p.approach_distance) return false;
        e.end_ms = t_ms + to_ms(p.duration);
        e.saved_mode = Vehicle::getSpeedMode(id);
        Vehicle::setSpeedMode(id, kSpeedModeIgnoreRightOfWay);
        break;
      }
      default:
        return false;
    }
    active_.push_back(e);
    busy_.insert(id);
    ++started_[kind];
    return true;
  });
}

void StressorEngine::advance(const SumoSession& session, Event& e, std::int64_t t_ms, std::int64_t step_ms) {
  // setSpeed commands the speed of the coming step, so aim at t + step.
  const double elapsed = static_cast<double>(t_ms + step_ms - e.start_ms) / 1000.0;
  if (e.kind == kHardBraking) {
    session.call(e.vehicle, "hard braking", [&] { Vehicle::setSpeed(e.vehicle, std::max(0.0, e.v0 - e.rate * elapsed)); });
  } else if (e.kind == kBurst) {
    session.call(e.vehicle, "acceleration burst", [&] { Vehicle::setSpeed(e.vehicle, e.v0 + e.rate * elapsed); });
  }
}

void StressorEngine::finish(const SumoSession& session, const Event& e) {
  session.call(e.vehicle, "ending a stressor event", [&] {
    switch (e.kind) {
      case kHardBraking:
      case kBurst:
        Vehicle::setSpeed(e.vehicle, -1.0);  // back to SUMO's car-following model
        Vehicle::setSpeedMode(e.vehicle, e.saved_mode);
        break;
      case kCutIn:
        Vehicle::setLaneChangeMode(e.vehicle, e.saved_mode);
        break;
      case kRightOfWay:
        Vehicle::setSpeedMode(e.vehicle, e.saved_mode);
        break;
      default:
        break;
    }
  });
}

void StressorEngine::on_step(const SumoSession& session, std::int64_t t_ms, std::size_t vehicles_on_road) {
  const std::int64_t step_ms = to_ms(session.step_length());
  for (std::size_t i = 0; i < active_.size();) {
    Event& e = active_[i];
    if (t_ms >= e.end_ms) {
      finish(session, e);
      busy_.erase(e.vehicle);
      active_.erase(active_.begin() + static_cast<std::ptrdiff_t>(i));
      continue;
    }
    advance(session, e, t_ms, step_ms);
    ++i;
  }

  const double rates[kNumKinds] = {st_.hard_braking.rate, st_.acceleration_bursts.rate, st_.cut_ins.rate,
                                   st_.right_of_way_violations.rate};
  const double shares[kNumKinds] = {st_.hard_braking.vehicle_share, st_.acceleration_bursts.vehicle_share,
                                    st_.cut_ins.vehicle_share, st_.right_of_way_violations.vehicle_share};
  std::vector<std::string> ids;
  bool have_ids = false;
  for (int k = 0; k < kNumKinds; ++k) {
    if (rates[k] <= 0 || vehicles_on_road == 0) continue;
    // Events per step: rate [1/(vehicle h)] x vehicles x step [h].
    const double lambda = rates[k] * static_cast<double>(vehicles_on_road) * session.step_length() / 3600.0;
    const int events = rng_.poisson(lambda);
    for (int n = 0; n < events; ++n) {
      if (!have_ids) {
        ids = session.call("", "listing vehicles", [] { return Vehicle::getIDList(); });
        have_ids = true;
      }
      if (ids.empty()) break;
      for (int attempt = 0; attempt < kPicksPerEvent; ++attempt) {
        const std::string& id = ids[rng_.index(ids.size())];
        if (busy_.count(id) || id == excluded_ || stable_unit(seed_, kKindNames[k], id) >= shares[k]) continue;
        if (try_start(session, static_cast<Kind>(k), id, t_ms)) {
          advance(session, active_.back(), t_ms, step_ms);
          break;
        }
      }
    }
  }
}

nlohmann::ordered_json StressorEngine::counts_json() const {
  nlohmann::ordered_json j;
  for (int k = 0; k < kNumKinds; ++k) j[kKindNames[k]] = started_[k];
  j["vehicles_with_driver_parameters"] = adjusted_;
  return j;
}

}  // namespace trajfuse::sim

// ---- Scripted events aimed at the ego -------------------------------------

namespace trajfuse::sim {

namespace {

// SUMO's default lane-change mode (1621), restored when an intruder is released.
constexpr int kLaneChangeModeDefault = 0b011001010101;
// No lane changes of its own while the script drives the intruder.
constexpr int kLaneChangeModeNone = 0;
// Give up on an intruder that never reached its cut-in gap.
constexpr std::int64_t kApproachTimeoutMs = 30000;
// m beyond the cut-in gap the ego's lane must be free for a free_approach cut-in.
constexpr double kCutInRoom = 30.0;
// A red-light runner holds its speed this long, well past the junction.
constexpr std::int64_t kRunnerHoldMs = 15000;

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

std::string number(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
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
      e.phase = e.event.kind == "cut_in" ? Phase::approaching : Phase::running;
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
          break;
        case Phase::cutting:
          // The lane-change request lives in the vehicle's TraCI influencer,
          // which the state file does not carry: issue it again.
          Vehicle::setLaneChangeMode(e.id, kLaneChangeModeCutIn);
          Vehicle::changeLane(e.id, e.target_lane, e.event.lane_change_duration);
          break;
        case Phase::braking:
          Vehicle::setLaneChangeMode(e.id, kLaneChangeModeNone);
          Vehicle::setSpeedMode(e.id, kSpeedModeNoDecelLimit);
          break;
        case Phase::running:
          Vehicle::setSpeedMode(e.id, kSpeedModeIgnoreRightOfWay);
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
        if (internal_lane(lane)) return;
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
        Vehicle::add(e.id, e.id + "_route", type_, "now", std::to_string(from), number(pos), number(std::max(0.0, v)));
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
        if (Vehicle::getRoadID(e.id) == Vehicle::getRoadID(ego_) && !internal_lane(Vehicle::getLaneID(ego_))) {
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
  (void)step_ms;
  const EgoEvent& ev = e.event;
  session.call(e.id, "scripting a red-light runner across the ego's path", [&] {
    switch (e.phase) {
      case Phase::waiting: {
        const std::string lane = Vehicle::getLaneID(ego_);
        if (internal_lane(lane)) return;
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
        const double pos =
            std::clamp(length - v * (d_ego / v_ego + ev.arrival_offset), 0.0, std::max(0.0, length - 1.0));
        libsumo::Route::add(e.id + "_route", ev.route);
        Vehicle::add(e.id, e.id + "_route", type_, "now", "0", number(pos), number(v));
        e.speed = v;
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
          Vehicle::setSpeedMode(e.id, kSpeedModeIgnoreRightOfWay);
        }
        if (t_ms >= e.phase_ms + kRunnerHoldMs) {
          release(session, e);
          return;
        }
        Vehicle::setSpeed(e.id, e.speed);
        return;
      }
      default:
        return;
    }
  });
}

nlohmann::ordered_json EgoEventEngine::counts_json() const {
  return {{"cut_in", started_cut_ins_}, {"red_light_runner", started_runners_}, {"skipped", skipped_}};
}

}  // namespace trajfuse::sim
