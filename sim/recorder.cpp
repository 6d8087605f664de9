#include "sim/recorder.hpp"

#include <libsumo/libsumo.h>

#include "sim/vehicle_geometry.hpp"

namespace trajfuse::sim {

std::string edge_of_lane(const std::string& lane) {
  const auto cut = lane.rfind('_');
  return cut == std::string::npos ? lane : lane.substr(0, cut);
}

Recorder::Recorder(std::string source, std::string scene, std::int64_t period_ms)
    : source_(std::move(source)), scene_(std::move(scene)), period_ms_(period_ms) {}

void Recorder::mark_gap(const std::string& vehicle) {
  const auto it = active_.find(vehicle);
  if (it != active_.end()) it->second.gap = true;
}

VehicleInfo read_vehicle_info(const SumoSession& session, const std::string& id) {
  using libsumo::Vehicle;
  VehicleInfo info;
  session.call(id, "reading the vehicle type", [&] {
    info.type = Vehicle::getTypeID(id);
    info.length = Vehicle::getLength(id);
    info.width = Vehicle::getWidth(id);
  });
  return info;
}

void Recorder::record(const SumoSession& session, std::int64_t t_ms, const std::vector<std::string>& ids) {
  read_states_by_getters(session, ids, states_);
  record_states(t_ms, states_, [&session](const std::string& id) { return read_vehicle_info(session, id); });
}

void Recorder::drop(const std::string& vehicle) {
  const auto it = active_.find(vehicle);
  if (it == active_.end()) return;
  tracks_[it->second.track].points.clear();
  tracks_[it->second.track].points.shrink_to_fit();
  it->second.gap = true;  // should it come back, it starts a new piece
}

void Recorder::record_states(std::int64_t t_ms, const std::vector<VehicleState>& states,
                             const VehicleInfoReader& info) {
  for (const VehicleState& s : states) {
    const std::string& id = s.id;
    auto [it, fresh] = active_.try_emplace(id);
    Active& a = it->second;
    if (fresh) {
      // Type and size do not change while a vehicle drives: read them once.
      VehicleInfo v = info(id);
      a.type = std::move(v.type);
      a.length = v.length;
      a.width = v.width;
    }
    if (fresh || a.gap || a.last_t != t_ms - period_ms_) {
      // A teleport, or a tick without the vehicle: never stitched into one history.
      if (!fresh && keep_last_ > 0) {
        tracks_[a.track].points.clear();
        tracks_[a.track].points.shrink_to_fit();
      }
      a.track = tracks_.size();
      Track track;
      track.source = source_;
      track.scene = scene_;
      track.agent = a.pieces == 0 ? id : id + "~" + std::to_string(a.pieces);
      track.type = a.type;
      tracks_.push_back(std::move(track));
      ++a.pieces;
      a.gap = false;
    }
    TrackPoint p;
    p.t_ms = t_ms;
    const double heading = compass_to_heading(s.angle);
    const Point2 c = centre_from_front(Point2(s.front_x, s.front_y), heading, a.length);
    p.x = c.x();
    p.y = c.y();
    p.heading = heading;
    p.speed = s.speed;
    p.accel = s.accel;
    p.lane = s.lane;
    p.edge = edge_of_lane(p.lane);
    p.length = a.length;
    p.width = a.width;
    quantize_track_point(p);
    auto& points = tracks_[a.track].points;
    if (keep_last_ > 0 && points.size() >= keep_last_) points.erase(points.begin());
    points.push_back(std::move(p));
    a.last_t = t_ms;
    ++points_;
  }
}

TrackSet Recorder::take_tracks() {
  TrackSet out = std::move(tracks_);
  tracks_.clear();
  active_.clear();
  sort_tracks(out);
  return out;
}

}  // namespace trajfuse::sim
