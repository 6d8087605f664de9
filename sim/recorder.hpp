#pragma once
// The recorder: every vehicle's state at every recording tick, as tracks
// (formats/tracks_csv.hpp). A vehicle that vanishes for a tick or teleports
// starts a new track "<id>~<k>" (k = 1, 2, ...), so no track has a gap.
#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "formats/tracks_csv.hpp"
#include "sim/session.hpp"
#include "sim/vehicle_states.hpp"

namespace trajfuse::sim {

// SUMO names lane i of edge E "E_i" (junction-internal ones too, ":J_0_1" of
// ":J_0"), so the edge is read off the lane id instead of asked for.
std::string edge_of_lane(const std::string& lane);

// What does not change while a vehicle drives: read once, when first seen.
struct VehicleInfo {
  std::string type;
  double length = 0.0, width = 0.0;
};
using VehicleInfoReader = std::function<VehicleInfo(const std::string& vehicle)>;
VehicleInfo read_vehicle_info(const SumoSession& session, const std::string& vehicle);

class Recorder {
 public:
  Recorder(std::string source, std::string scene, std::int64_t period_ms);

  // True when `t_ms` is a recording tick (a multiple of the period).
  bool is_tick(std::int64_t t_ms) const { return t_ms % period_ms_ == 0; }
  // Marks a vehicle whose next point must start a new track (teleports).
  void mark_gap(const std::string& vehicle);
  // Records every vehicle in `ids` (the vehicles on the road now) at `t_ms`.
  // The states are read by getters (sim/vehicle_states.hpp).
  void record(const SumoSession& session, std::int64_t t_ms, const std::vector<std::string>& ids);
  // The same from states read by the caller (getters or subscriptions);
  // `info` is asked once per vehicle, the first time it is seen.
  void record_states(std::int64_t t_ms, const std::vector<VehicleState>& states, const VehicleInfoReader& info);

  // Live mode (trajfuse live): every track keeps only its last `points`
  // points, a vehicle's earlier piece is emptied when it starts a new one,
  // and drop() empties the piece of a vehicle that left, so the memory
  // follows the vehicles on the road, not the length of the run. 0: keep all.
  void keep_last(std::size_t points) { keep_last_ = points; }
  void drop(const std::string& vehicle);

  // The track a vehicle's points go to now (the closed loop reads the live
  // histories from it); null for a vehicle never recorded.
  const Track* current_track(const std::string& vehicle) const {
    const auto it = active_.find(vehicle);
    return it == active_.end() ? nullptr : &tracks_[it->second.track];
  }
  std::size_t vehicles_seen() const { return active_.size(); }
  std::size_t points() const { return points_; }
  // All tracks, sorted (sort_tracks). The recorder is empty afterwards.
  TrackSet take_tracks();

 private:
  struct Active {
    std::size_t track = 0;      // index into tracks_
    std::int64_t last_t = -1;   // time of the last point
    int pieces = 0;             // tracks started for this vehicle
    bool gap = false;
    std::string type;
    double length = 0.0, width = 0.0;
  };

  std::string source_, scene_;
  std::int64_t period_ms_;
  std::unordered_map<std::string, Active> active_;
  TrackSet tracks_;
  std::size_t points_ = 0;
  std::size_t keep_last_ = 0;
  std::vector<VehicleState> states_;  // record()'s scratch
};

}  // namespace trajfuse::sim
