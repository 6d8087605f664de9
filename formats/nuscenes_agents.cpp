#include "formats/nuscenes_agents.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <unordered_set>

namespace trajfuse {

namespace {

bool contains(const std::string& s, const std::string& word) { return s.find(word) != std::string::npos; }

std::int64_t frame_ms(std::uint32_t frame, const NuScenesImportConfig& c) {
  return static_cast<std::int64_t>(frame) * static_cast<std::int64_t>(std::llround(c.keyframe_period * 1000.0));
}

TrackPoint point_at(std::int64_t t_ms, double x, double y, double yaw, double length, double width) {
  TrackPoint p;
  p.t_ms = t_ms;
  p.x = x;
  p.y = y;
  p.heading = yaw;
  p.length = length;
  p.width = width;
  quantize_track_point(p);
  return p;
}

Track ego_track(const NuScene& scene, const NuScenesImportConfig& c) {
  Track t;
  t.source = kNuScenesSource;
  t.scene = scene.name;
  t.agent = c.ego_agent;
  t.type = "ego";
  for (std::uint32_t k = 0; k < scene.ego.size(); ++k) {
    const NuPose& p = scene.ego[k];
    t.points.push_back(point_at(frame_ms(k, c), p.x, p.y, p.yaw, c.ego_length, c.ego_width));
  }
  return t;
}

}  // namespace

AgentVerdict classify_annotation(const std::string& category, bool excluded_attribute,
                                 const NuScenesImportConfig& config) {
  if (!contains(category, config.vehicle_category)) return AgentVerdict::kNotVehicle;
  for (const auto& w : config.excluded_category_words) {
    if (contains(category, w)) return AgentVerdict::kTwoWheeler;
  }
  return excluded_attribute ? AgentVerdict::kExcludedAttribute : AgentVerdict::kVehicle;
}

NuScenesTracks build_nuscenes_tracks(const NuScenesData& data, const std::vector<bool>& selected,
                                     const NuScenesImportConfig& config) {
  NuScenesTracks out;
  NuScenesTrackStats& st = out.stats;
  for (std::size_t s = 0; s < data.scenes.size(); ++s) {
    if (!selected[s]) continue;
    ++st.scenes;
    st.keyframes += data.scenes[s].keyframes.size();
    out.tracks.push_back(ego_track(data.scenes[s], config));
  }
  std::unordered_set<Token, TokenHash> instances;
  // Chains start at their heads (prev ""); validate_chains guaranteed the rest.
  for (const NuAnnotation& head : data.annotations) {
    if (!head.prev.null() || !selected[head.scene]) continue;
    const NuScene& scene = data.scenes[head.scene];
    Track current;
    std::uint32_t last_frame = 0;
    std::size_t pieces = 0;
    auto close = [&] {
      if (current.points.empty()) return;
      ++pieces;
      out.tracks.push_back(std::move(current));
      current = Track{};
    };
    for (const NuAnnotation* a = &head;; a = &data.annotations[data.annotation_index.at(a->next)]) {
      ++st.annotations;
      const AgentVerdict v = classify_annotation(data.categories[a->category], a->excluded_attribute, config);
      if (v == AgentVerdict::kVehicle) {
        ++st.vehicle_annotations;
        if (!current.points.empty() && a->frame != last_frame + 1) close();
        if (current.points.empty()) {
          current.source = kNuScenesSource;
          current.scene = scene.name;
          current.agent = a->instance.hex();
          current.type = data.categories[a->category];
        }
        current.points.push_back(point_at(frame_ms(a->frame, config), a->x, a->y, a->yaw, a->length, a->width));
        last_frame = a->frame;
      } else {
        if (v == AgentVerdict::kNotVehicle) ++st.not_vehicle;
        if (v == AgentVerdict::kTwoWheeler) ++st.two_wheeler;
        if (v == AgentVerdict::kExcludedAttribute) ++st.excluded_attribute;
        close();
      }
      if (a->next.null()) break;
    }
    close();
    if (pieces > 0) {
      instances.insert(head.instance);
      st.tracks += pieces;
      st.cut_at_gaps += pieces - 1;
    }
  }
  st.vehicle_instances = instances.size();
  // sort_tracks' order, pieces of one instance by time so the order is total.
  std::sort(out.tracks.begin(), out.tracks.end(), [](const Track& a, const Track& b) {
    return std::tie(a.scene, a.agent, a.points.front().t_ms) < std::tie(b.scene, b.agent, b.points.front().t_ms);
  });
  return out;
}

}  // namespace trajfuse
