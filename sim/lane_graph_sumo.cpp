#include "sim/lane_graph_sumo.hpp"

#include <libsumo/libsumo.h>

#include <algorithm>

namespace trajfuse::sim {

namespace {
bool cars_may_use(const std::string& lane) {
  const auto allowed = libsumo::Lane::getAllowed(lane);
  if (!allowed.empty()) return std::find(allowed.begin(), allowed.end(), "passenger") != allowed.end();
  const auto disallowed = libsumo::Lane::getDisallowed(lane);
  return std::find(disallowed.begin(), disallowed.end(), "passenger") == disallowed.end();
}
}  // namespace

std::vector<LaneInfo> read_sumo_lanes(const SumoSession& session) {
  return session.call("", "reading the lane graph", [] {
    std::vector<LaneInfo> lanes;
    for (const auto& id : libsumo::Lane::getIDList()) {
      if (!cars_may_use(id)) continue;
      LaneInfo info;
      info.id = id;
      info.edge = libsumo::Lane::getEdgeID(id);
      info.internal = is_internal_lane(id);
      for (const auto& p : libsumo::Lane::getShape(id).value) info.shape.emplace_back(p.x, p.y);
      for (const auto& link : libsumo::Lane::getLinks(id)) {
        // A link through a junction continues on its internal lane, which
        // links on to the approached lane itself.
        info.successors.push_back(link.approachedInternal.empty() ? link.approachedLane : link.approachedInternal);
      }
      lanes.push_back(std::move(info));
    }
    std::sort(lanes.begin(), lanes.end(), [](const LaneInfo& a, const LaneInfo& b) { return a.id < b.id; });
    return lanes;
  });
}

}  // namespace trajfuse::sim
