#pragma once
// Reading every vehicle's state at a recording tick, two ways (issue 19 item
// 3): one libsumo getter per value per vehicle (what the recorder always did),
// or a variable subscription per vehicle whose results SUMO fills in during
// its own step (libsumo::Vehicle::subscribe / getAllSubscriptionResults).
// Both give the very same doubles; which is faster is measured in
// bench/README.md ("City scale"). The recorder turns the states into tracks.
#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

#include "sim/session.hpp"

namespace trajfuse::sim {

// One vehicle as SUMO reports it (front bumper, compass degrees).
struct VehicleState {
  std::string id;
  double front_x = 0.0, front_y = 0.0;
  double angle = 0.0;  // compass degrees
  double speed = 0.0, accel = 0.0;
  std::string lane;
};

enum class StateRead { getters, subscriptions };
StateRead parse_state_read(const std::string& name);  // InputError naming the valid ones
const char* to_string(StateRead r);

// The states of `ids` by getters, in the order of `ids`.
void read_states_by_getters(const SumoSession& session, const std::vector<std::string>& ids,
                            std::vector<VehicleState>& out);

// The subscription way: subscribe() every departure right after the step it
// departed in; read() then takes the results SUMO computed in its last step.
// A vehicle without results yet (it departed in this very step, or a
// vehicle inserted by trajfuse) is read by getters, so read() always answers
// for every id, in the order of `ids`.
class StateSubscriptions {
 public:
  void subscribe(const SumoSession& session, const std::vector<std::string>& departed);
  void read(const SumoSession& session, const std::vector<std::string>& ids, std::vector<VehicleState>& out);
  std::size_t read_by_getters() const { return by_getters_; }

 private:
  std::unordered_set<std::string> subscribed_;
  std::size_t by_getters_ = 0;
  std::vector<std::string> missing_;
  std::vector<VehicleState> missing_states_;
};

}  // namespace trajfuse::sim
