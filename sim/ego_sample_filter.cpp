#include "sim/ego_sample_filter.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace trajfuse::sim {

namespace {

// The point of `tr` at exactly `t_ms`, if any (points are sorted by time).
const TrackPoint* point_at(const Track& tr, std::int64_t t_ms) {
  const auto it = std::lower_bound(tr.points.begin(), tr.points.end(), t_ms,
                                   [](const TrackPoint& p, std::int64_t t) { return p.t_ms < t; });
  return it != tr.points.end() && it->t_ms == t_ms ? &*it : nullptr;
}

}  // namespace

EgoSampleFilter::EgoSampleFilter(const TrackSet& tracks, std::string ego_id, double radius)
    : tracks_(tracks), ego_id_(std::move(ego_id)), radius_(radius) {
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    by_agent_.emplace(tracks_[i].agent, i);
    if (is_ego(tracks_[i].agent)) ego_tracks_.push_back(i);
  }
}

bool EgoSampleFilter::is_ego(const std::string& agent) const {
  return agent == ego_id_ || agent.rfind(ego_id_ + "~", 0) == 0;
}

bool EgoSampleFilter::keep(const Sample& s) const {
  if (is_ego(s.agent)) return false;
  const auto it = by_agent_.find(s.agent);
  if (it == by_agent_.end()) return false;
  const auto t_ms = static_cast<std::int64_t>(std::llround(s.t * 1000.0));
  const TrackPoint* target = point_at(tracks_[it->second], t_ms);
  if (target == nullptr) return false;
  for (std::size_t e : ego_tracks_) {
    if (const TrackPoint* ego = point_at(tracks_[e], t_ms)) {
      return std::hypot(target->x - ego->x, target->y - ego->y) <= radius_;
    }
  }
  return false;
}

}  // namespace trajfuse::sim
