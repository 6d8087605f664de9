// The resolved scenario as JSON, in the nesting of the YAML files.
#include <type_traits>

#include "scenario/scenario.hpp"

namespace trajfuse::sim {

namespace {

using Json = nlohmann::ordered_json;

Json range_json(const Range& r) { return Json::array({r.lo, r.hi}); }

Json optional_json(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

Json vehicle_class_json(const VehicleClass& v) {
  return {{"length", v.length},   {"width", v.width},         {"accel", v.accel},
          {"decel", v.decel},     {"emergency_decel", v.emergency_decel},
          {"max_speed", v.max_speed}, {"min_gap", v.min_gap}};
}

Json road_json(const Road& road) {
  return std::visit(
      [](const auto& r) -> Json {
        using R = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<R, HighwayRoad>) {
          return {{"length", r.length}, {"lanes", r.lanes}, {"speed_limit", r.speed_limit}};
        } else if constexpr (std::is_same_v<R, StopAndGoRoad>) {
          return {{"length", r.length},
                  {"lanes", r.lanes},
                  {"speed_limit", r.speed_limit},
                  {"bottleneck_start", r.bottleneck_start},
                  {"bottleneck_length", r.bottleneck_length},
                  {"bottleneck_lanes", r.bottleneck_lanes},
                  {"bottleneck_speed", r.bottleneck_speed}};
        } else if constexpr (std::is_same_v<R, OnrampMergeRoad>) {
          return {{"upstream_length", r.upstream_length},
                  {"merge_length", r.merge_length},
                  {"downstream_length", r.downstream_length},
                  {"lanes", r.lanes},
                  {"speed_limit", r.speed_limit},
                  {"ramp_length", r.ramp_length},
                  {"ramp_angle", r.ramp_angle},
                  {"ramp_speed", r.ramp_speed},
                  {"ramp_share", r.ramp_share}};
        } else if constexpr (std::is_same_v<R, UrbanGridRoad>) {
          return {{"rows", r.rows},
                  {"cols", r.cols},
                  {"block_length", r.block_length},
                  {"arm_length", r.arm_length},
                  {"lanes", r.lanes},
                  {"speed_limit", r.speed_limit},
                  {"green_time", r.green_time},
                  {"yellow_time", r.yellow_time}};
        } else if constexpr (std::is_same_v<R, CurvesRoad>) {
          return {{"radii", r.radii},
                  {"bend_angle", r.bend_angle},
                  {"straight_length", r.straight_length},
                  {"lanes", r.lanes},
                  {"speed_limit", r.speed_limit},
                  {"lateral_accel", r.lateral_accel},
                  {"shape_step", r.shape_step}};
        } else if constexpr (std::is_same_v<R, RoundaboutRoad>) {
          return {{"arms", r.arms},
                  {"radius", r.radius},
                  {"arm_length", r.arm_length},
                  {"ring_lanes", r.ring_lanes},
                  {"ring_speed", r.ring_speed},
                  {"arm_speed", r.arm_speed},
                  {"shape_step", r.shape_step}};
        } else {
          return {{"config", r.config},
                  {"net", r.net},
                  {"routes", r.routes},
                  {"additional", r.additional},
                  {"step_length", optional_json(r.step_length)},
                  {"args", r.args}};
        }
      },
      road);
}

Json stressors_json(const Stressors& st) {
  Json j;
  j["drivers"] = {{"sigma", optional_json(st.drivers.sigma)}, {"tau", optional_json(st.drivers.tau)}};
  const auto& lc = st.assertive_lane_changes;
  j["assertive_lane_changes"] = {{"share", lc.share},
                                 {"lc_assertive", lc.lc_assertive},
                                 {"lc_speed_gain", lc.lc_speed_gain},
                                 {"lc_cooperative", lc.lc_cooperative},
                                 {"lc_impatience", lc.lc_impatience},
                                 {"min_gap", lc.min_gap}};
  const auto& hb = st.hard_braking;
  j["hard_braking"] = {{"rate", hb.rate},
                       {"vehicle_share", hb.vehicle_share},
                       {"decel", range_json(hb.decel)},
                       {"duration", range_json(hb.duration)},
                       {"min_speed", hb.min_speed}};
  const auto& ab = st.acceleration_bursts;
  j["acceleration_bursts"] = {{"rate", ab.rate},
                              {"vehicle_share", ab.vehicle_share},
                              {"accel", range_json(ab.accel)},
                              {"duration", range_json(ab.duration)},
                              {"min_gap_ahead", ab.min_gap_ahead}};
  const auto& ci = st.cut_ins;
  j["cut_ins"] = {{"rate", ci.rate},
                  {"vehicle_share", ci.vehicle_share},
                  {"gap_behind", range_json(ci.gap_behind)},
                  {"min_speed", ci.min_speed},
                  {"duration", ci.duration}};
  const auto& row = st.right_of_way_violations;
  j["right_of_way_violations"] = {{"rate", row.rate},
                                  {"vehicle_share", row.vehicle_share},
                                  {"approach_distance", row.approach_distance},
                                  {"duration", row.duration}};
  // Written only when present, so the scenarios without them hash as before.
  if (!st.ego_events.empty()) {
    Json events = Json::array();
    for (const auto& e : st.ego_events) {
      events.push_back({{"kind", e.kind}, {"at", e.at}, {"side", e.side}, {"behind", e.behind},
                        {"speed_delta", e.speed_delta}, {"gap", e.gap},
                        {"lane_change_duration", e.lane_change_duration}, {"cut_speed_delta", e.cut_speed_delta},
                        {"brake_decel", e.brake_decel}, {"brake_delay", e.brake_delay},
                        {"brake_duration", e.brake_duration}, {"route", e.route},
                        {"trigger_distance", e.trigger_distance}});
      // The difficulty keys added by issue 20 only when set, so the scenarios without them hash as before.
      if (e.runner_speed != 0.0) events.back()["runner_speed"] = e.runner_speed;
      if (e.pre_brake_decel != 0.0) events.back()["pre_brake_decel"] = e.pre_brake_decel;
      if (e.pre_brake_duration != 0.0) events.back()["pre_brake_duration"] = e.pre_brake_duration;
      if (e.arrival_offset != 0.0) events.back()["arrival_offset"] = e.arrival_offset;
      if (e.free_approach) events.back()["free_approach"] = true;
      if (e.runner_accel != 0.0) events.back()["runner_accel"] = e.runner_accel;
      if (e.kind == "turn_across") events.back()["turn_speed"] = e.turn_speed;
      if (e.kind == "ramp_merge") {
        events.back()["merge_speed"] = e.merge_speed;
        events.back()["merge_accel"] = e.merge_accel;
      }
      if (e.kind == "pull_out") {
        events.back()["ahead"] = e.ahead;
        events.back()["pull_accel"] = e.pull_accel;
      }
    }
    j["ego_events"] = events;
  }
  return j;
}

}  // namespace

nlohmann::ordered_json scenario_to_json(const Scenario& s) {
  Json j;
  j["name"] = s.name;
  j["family"] = family_name(s.family);
  j["description"] = s.description;
  j["duration"] = s.duration;
  j["warmup"] = s.warmup;
  if (s.family == Family::kSumo) {
    j["sumo"] = road_json(s.road);
  } else {
    j["road"] = road_json(s.road);
    j["traffic"] = {{"demand", s.traffic.demand},
                    {"truck_share", s.traffic.truck_share},
                    {"speed_dev", s.traffic.speed_dev},
                    {"car", vehicle_class_json(s.traffic.car)},
                    {"truck", vehicle_class_json(s.traffic.truck)}};
  }
  j["stressors"] = stressors_json(s.stressors);
  j["perception"] = perception_config_to_json(s.perception);
  j["collisions"] = {{"action", s.collisions.action},
                     {"check_junctions", s.collisions.check_junctions},
                     {"time_to_teleport", s.collisions.time_to_teleport}};
  if (s.ego) {
    j["ego"] = {{"id", s.ego->id},
                {"depart", optional_json(s.ego->depart)},
                {"route", s.ego->route},
                {"type", s.ego->type}};
    // Written only when set, so the scenarios without them hash as before.
    if (const auto& p = s.ego->speed_profile) {
      j["ego"]["speed_profile"] = {{"speed", range_json(p->speed)},
                                   {"stop_share", p->stop_share},
                                   {"accel", range_json(p->accel)},
                                   {"decel", range_json(p->decel)},
                                   {"hold", range_json(p->hold)}};
    }
    if (s.ego->sample_radius) j["ego"]["sample_radius"] = *s.ego->sample_radius;
  } else {
    j["ego"] = nullptr;
  }
  return j;
}

}  // namespace trajfuse::sim
