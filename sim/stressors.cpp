#include "sim/stressors.hpp"

#include <libsumo/libsumo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "formats/time_ms.hpp"
#include "sim/lane_graph.hpp"

namespace trajfuse::sim {

namespace {

using libsumo::Vehicle;

constexpr const char* kKindNames[] = {"hard_braking", "acceleration_bursts", "cut_ins",
                                      "right_of_way_violations"};
// Random vehicles tried per event before giving up on it for this step.
constexpr int kPicksPerEvent = 8;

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
        if (v < p.min_speed || is_internal_lane(lane)) return false;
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
        if (is_internal_lane(lane) || v < 1.0) return false;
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
