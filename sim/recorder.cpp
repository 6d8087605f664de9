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

void Recorder::record(const SumoSession& session, std::int64_t t_ms, const std::vector<std::string>& ids) {
  using libsumo::Vehicle;
  for (const auto& id : ids) {
    auto [it, fresh] = active_.try_emplace(id);
    Active& a = it->second;
    if (fresh) {
      // Type and size do not change while a vehicle drives: read them once.
      session.call(id, "reading the vehicle type", [&] {
        a.type = Vehicle::getTypeID(id);
        a.length = Vehicle::getLength(id);
        a.width = Vehicle::getWidth(id);
      });
    }
    if (fresh || a.gap || a.last_t != t_ms - period_ms_) {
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
    session.call(id, "recording the vehicle state", [&] {
      const auto front = Vehicle::getPosition(id);
      const double heading = compass_to_heading(Vehicle::getAngle(id));
      const Point2 c = centre_from_front(Point2(front.x, front.y), heading, a.length);
      p.x = c.x();
      p.y = c.y();
      p.heading = heading;
      p.speed = Vehicle::getSpeed(id);
      p.accel = Vehicle::getAcceleration(id);
      p.lane = Vehicle::getLaneID(id);
      p.edge = edge_of_lane(p.lane);
    });
    p.length = a.length;
    p.width = a.width;
    quantize_track_point(p);
    tracks_[a.track].points.push_back(std::move(p));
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
