#include "sim/vehicle_states.hpp"

#include <libsumo/libsumo.h>

#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {

using libsumo::Vehicle;

// The variables read for every vehicle at a tick (libsumo/TraCIConstants.h).
const std::vector<int> kVariables = {libsumo::VAR_POSITION, libsumo::VAR_ANGLE, libsumo::VAR_SPEED,
                                     libsumo::VAR_ACCELERATION, libsumo::VAR_LANE_ID};

template <class T>
const T& result(const libsumo::TraCIResults& r, int var, const std::string& id) {
  const auto it = r.find(var);
  const T* v = it == r.end() ? nullptr : dynamic_cast<const T*>(it->second.get());
  if (v == nullptr) throw RuntimeFailure("vehicle '" + id + "': subscription result " + std::to_string(var) + " missing");
  return *v;
}

}  // namespace

StateRead parse_state_read(const std::string& name) {
  if (name == "getters") return StateRead::getters;
  if (name == "subscriptions") return StateRead::subscriptions;
  throw InputError("unknown state read '" + name + "' (valid: getters, subscriptions)");
}

const char* to_string(StateRead r) { return r == StateRead::getters ? "getters" : "subscriptions"; }

void read_states_by_getters(const SumoSession& session, const std::vector<std::string>& ids,
                            std::vector<VehicleState>& out) {
  out.resize(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::string& id = ids[i];
    VehicleState& s = out[i];
    s.id = id;
    session.call(id, "recording the vehicle state", [&] {
      const auto front = Vehicle::getPosition(id);
      s.front_x = front.x;
      s.front_y = front.y;
      s.angle = Vehicle::getAngle(id);
      s.speed = Vehicle::getSpeed(id);
      s.accel = Vehicle::getAcceleration(id);
      s.lane = Vehicle::getLaneID(id);
    });
  }
}

void StateSubscriptions::subscribe(const SumoSession& session, const std::vector<std::string>& departed) {
  for (const auto& id : departed) {
    if (!subscribed_.insert(id).second) continue;
    session.call(id, "subscribing to the vehicle state", [&] { Vehicle::subscribe(id, kVariables); });
  }
}

void StateSubscriptions::read(const SumoSession& session, const std::vector<std::string>& ids,
                              std::vector<VehicleState>& out) {
  // libsumo hands out a copy of all results: one call per tick, not per vehicle.
  const libsumo::SubscriptionResults all =
      session.call("", "reading the subscription results", [] { return Vehicle::getAllSubscriptionResults(); });
  out.resize(ids.size());
  missing_.clear();
  std::vector<std::size_t> missing_at;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::string& id = ids[i];
    const auto it = all.find(id);
    if (it == all.end() || it->second.empty()) {
      missing_.push_back(id);
      missing_at.push_back(i);
      continue;
    }
    VehicleState& s = out[i];
    s.id = id;
    session.call(id, "reading the vehicle's subscription", [&] {
      const auto& pos = result<libsumo::TraCIPosition>(it->second, libsumo::VAR_POSITION, id);
      s.front_x = pos.x;
      s.front_y = pos.y;
      s.angle = result<libsumo::TraCIDouble>(it->second, libsumo::VAR_ANGLE, id).value;
      s.speed = result<libsumo::TraCIDouble>(it->second, libsumo::VAR_SPEED, id).value;
      s.accel = result<libsumo::TraCIDouble>(it->second, libsumo::VAR_ACCELERATION, id).value;
      s.lane = result<libsumo::TraCIString>(it->second, libsumo::VAR_LANE_ID, id).value;
    });
  }
  if (missing_.empty()) return;
  read_states_by_getters(session, missing_, missing_states_);
  for (std::size_t k = 0; k < missing_.size(); ++k) out[missing_at[k]] = std::move(missing_states_[k]);
  by_getters_ += missing_.size();
  // From the next step on, SUMO fills their results too (also a vehicle
  // present from the start, or an id used again after its vehicle left).
  for (const auto& id : missing_) {
    subscribed_.insert(id);
    session.call(id, "subscribing to the vehicle state", [&] { Vehicle::subscribe(id, kVariables); });
  }
}

}  // namespace trajfuse::sim
