// The straight-road families: highway, stop_and_go (lane drop), onramp_merge.
// All run along +x from the origin; lanes spread to the right of y = 0.
#include <cmath>

#include "predictor/math.hpp"
#include "scenario/family_layout.hpp"

namespace trajfuse::sim {

FamilyLayout layout_highway(const HighwayRoad& road, const Traffic& traffic) {
  FamilyLayout l;
  l.network.nodes = {{"start", {0.0, 0.0}}, {"end", {road.length, 0.0}}};
  l.network.edges = {{"highway", "start", "end", road.lanes, road.speed_limit, {}, "right"}};
  add_lane_flows(l, "main", "highway", "highway", traffic.demand, road.lanes);
  l.main_route = {"highway"};
  return l;
}

FamilyLayout layout_stop_and_go(const StopAndGoRoad& road, const Traffic& traffic) {
  FamilyLayout l;
  const double b0 = road.bottleneck_start, b1 = road.bottleneck_start + road.bottleneck_length;
  l.network.nodes = {{"start", {0.0, 0.0}}, {"narrow", {b0, 0.0}}, {"wide", {b1, 0.0}}, {"end", {road.length, 0.0}}};
  l.network.edges = {{"upstream", "start", "narrow", road.lanes, road.speed_limit, {}, "right"},
                     {"bottleneck", "narrow", "wide", road.bottleneck_lanes, road.bottleneck_speed, {}, "right"},
                     {"downstream", "wide", "end", road.lanes, road.speed_limit, {}, "right"}};
  add_lane_flows(l, "main", "upstream", "downstream", traffic.demand, road.lanes);
  l.main_route = {"upstream", "bottleneck", "downstream"};
  return l;
}

FamilyLayout layout_onramp_merge(const OnrampMergeRoad& road, const Traffic& traffic) {
  FamilyLayout l;
  const double m0 = road.upstream_length, m1 = m0 + road.merge_length;
  const double end = m1 + road.downstream_length;
  const double a = road.ramp_angle * kPi / 180.0;
  const Point2 ramp_start(m0 - road.ramp_length * std::cos(a), -road.ramp_length * std::sin(a));
  l.network.nodes = {{"start", {0.0, 0.0}},
                     {"merge_begin", {m0, 0.0}},
                     {"merge_end", {m1, 0.0}},
                     {"end", {end, 0.0}},
                     {"ramp_start", ramp_start}};
  // Lanes spread right of y = 0, so main lane i of `upstream` lines up with
  // lane i + 1 of `merge`; lane 0 of `merge` is the acceleration lane.
  l.network.edges = {{"upstream", "start", "merge_begin", road.lanes, road.speed_limit, {}, "right"},
                     {"merge", "merge_begin", "merge_end", road.lanes + 1, road.speed_limit, {}, "right"},
                     {"downstream", "merge_end", "end", road.lanes, road.speed_limit, {}, "right"},
                     {"ramp", "ramp_start", "merge_begin", 1, road.ramp_speed, {}, "right"}};
  for (int i = 0; i < road.lanes; ++i) {
    l.network.connections.push_back({"upstream", "merge", i, i + 1});
    l.network.connections.push_back({"merge", "downstream", i + 1, i});
  }
  // The acceleration lane ends: ramp vehicles must merge before merge_end.
  l.network.connections.push_back({"ramp", "merge", 0, 0});
  add_lane_flows(l, "main", "upstream", "downstream", traffic.demand * (1.0 - road.ramp_share), road.lanes);
  add_lane_flows(l, "ramp", "ramp", "downstream", traffic.demand * road.ramp_share, 1);
  l.main_route = {"upstream", "merge", "downstream"};
  return l;
}

}  // namespace trajfuse::sim
