#include "scenario/scenario.hpp"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <type_traits>

#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {

constexpr std::pair<Family, const char*> kFamilyNames[] = {
    {Family::kHighway, "highway"},         {Family::kStopAndGo, "stop_and_go"},
    {Family::kOnrampMerge, "onramp_merge"}, {Family::kUrbanGrid, "urban_grid"},
    {Family::kCurves, "curves"},           {Family::kRoundabout, "roundabout"},
    {Family::kSumo, "sumo"}};

// The hardest braking a hard-braking event may ask for (issue 3: "up to 8 m/s^2",
// the a_min of method.md section 2).
constexpr double kMaxHardBrakingDecel = 8.0;

bool whole_ms(double seconds) {
  const double ms = seconds * 1000.0;
  return std::isfinite(ms) && std::abs(ms - std::round(ms)) <= 1e-6;
}

}  // namespace

std::string family_name(Family f) {
  for (const auto& [fam, name] : kFamilyNames) {
    if (fam == f) return name;
  }
  return "unknown";
}

Family family_from_name(const std::string& name) {
  for (const auto& [fam, n] : kFamilyNames) {
    if (name == n) return fam;
  }
  std::string known;
  for (const auto& [fam, n] : kFamilyNames) known += (known.empty() ? "" : ", ") + std::string(n);
  throw InputError("unknown family '" + name + "' (known: " + known + ")");
}

Scenario default_scenario(Family family) {
  Scenario s;
  s.family = family;
  s.name = family_name(family);
  s.stressors.drivers.sigma = 0.5;
  s.stressors.drivers.tau = 1.0;
  switch (family) {
    case Family::kHighway:
      s.description = "multi-lane motorway, free flow with injected hard braking and acceleration bursts";
      s.road = HighwayRoad{};
      s.traffic.demand = 4500.0;
      s.stressors.assertive_lane_changes.share = 0.2;
      s.stressors.hard_braking.rate = 20.0;
      s.stressors.acceleration_bursts.rate = 10.0;
      s.stressors.cut_ins.rate = 10.0;
      break;
    case Family::kStopAndGo:
      s.description = "dense traffic upstream of a lane drop: queues and shock waves";
      s.road = StopAndGoRoad{};
      s.warmup = 120.0;
      s.traffic.demand = 3000.0;
      s.stressors.drivers.sigma = 0.8;
      s.stressors.assertive_lane_changes.share = 0.1;
      s.stressors.hard_braking.rate = 6.0;
      s.stressors.hard_braking.min_speed = 5.0;
      s.stressors.cut_ins.rate = 5.0;
      break;
    case Family::kOnrampMerge:
      s.description = "on-ramp traffic accelerating along an acceleration lane and cutting in";
      s.road = OnrampMergeRoad{};
      s.traffic.demand = 3600.0;
      s.stressors.assertive_lane_changes.share = 0.3;
      s.stressors.hard_braking.rate = 4.0;
      s.stressors.acceleration_bursts.rate = 10.0;
      s.stressors.cut_ins.rate = 10.0;
      break;
    case Family::kUrbanGrid:
      s.description = "signalised grid with left and right turns and straight traffic";
      s.road = UrbanGridRoad{};
      s.warmup = 120.0;
      s.traffic.demand = 1500.0;
      s.traffic.truck_share = 0.05;
      s.stressors.hard_braking.rate = 4.0;
      s.stressors.hard_braking.min_speed = 6.0;
      s.stressors.right_of_way_violations.rate = 10.0;
      break;
    case Family::kCurves:
      s.description = "a winding road with left and right bends of several radii";
      s.road = CurvesRoad{};
      s.traffic.demand = 1200.0;
      s.stressors.hard_braking.rate = 4.0;
      break;
    case Family::kRoundabout:
      s.description = "a single-lane roundabout with four arms";
      s.road = RoundaboutRoad{};
      s.traffic.demand = 1600.0;
      s.traffic.truck_share = 0.05;
      s.stressors.hard_braking.rate = 2.0;
      s.stressors.hard_braking.min_speed = 6.0;
      s.stressors.right_of_way_violations.rate = 6.0;
      break;
    case Family::kSumo:
      // An existing scenario runs as it is: no driver changes, no stressors.
      s.description = "an existing SUMO scenario";
      s.road = ExternalScenario{};
      s.duration = 3600.0;
      s.warmup = 0.0;
      s.stressors.drivers = {};
      break;
  }
  return s;
}

Scenario external_scenario(const std::string& name, ExternalScenario files) {
  Scenario s = default_scenario(Family::kSumo);
  s.name = name;
  s.road = std::move(files);
  return s;
}

namespace {

// The rules every scenario key is checked with; each failure names the key.
struct KeyCheck {
  const std::string& where;
  [[noreturn]] void bad(const std::string& key, const std::string& what) const {
    throw InputError(where + ": key '" + key + "' " + what);
  }
  void positive(const std::string& key, double v) const {
    if (!(v > 0)) bad(key, "must be positive");
  }
  void share(const std::string& key, double v) const {
    if (!(v >= 0 && v <= 1)) bad(key, "must be between 0 and 1");
  }
  void lanes(const std::string& key, int v) const {
    if (v < 1 || v > 8) bad(key, "must be between 1 and 8");
  }
  void range(const std::string& key, const Range& r) const {
    if (!(r.lo > 0 && r.lo <= r.hi)) bad(key, "must be [lo, hi] with 0 < lo <= hi");
  }
};

void validate_road(const Scenario& s, const KeyCheck& ck) {
  std::visit(
      [&](const auto& road) {
        using R = std::decay_t<decltype(road)>;
        if constexpr (std::is_same_v<R, HighwayRoad>) {
          ck.positive("road.length", road.length);
          ck.lanes("road.lanes", road.lanes);
          ck.positive("road.speed_limit", road.speed_limit);
        } else if constexpr (std::is_same_v<R, StopAndGoRoad>) {
          ck.positive("road.length", road.length);
          ck.lanes("road.lanes", road.lanes);
          ck.positive("road.speed_limit", road.speed_limit);
          ck.positive("road.bottleneck_start", road.bottleneck_start);
          ck.positive("road.bottleneck_length", road.bottleneck_length);
          if (road.bottleneck_start + road.bottleneck_length >= road.length) {
            ck.bad("road.bottleneck_length", "must end before the road does");
          }
          ck.lanes("road.bottleneck_lanes", road.bottleneck_lanes);
          ck.positive("road.bottleneck_speed", road.bottleneck_speed);
        } else if constexpr (std::is_same_v<R, OnrampMergeRoad>) {
          ck.positive("road.upstream_length", road.upstream_length);
          ck.positive("road.merge_length", road.merge_length);
          ck.positive("road.downstream_length", road.downstream_length);
          ck.lanes("road.lanes", road.lanes);
          if (road.lanes > 7) ck.bad("road.lanes", "must be at most 7 (the merge adds one)");
          ck.positive("road.speed_limit", road.speed_limit);
          ck.positive("road.ramp_length", road.ramp_length);
          if (!(road.ramp_angle > 0 && road.ramp_angle < 90)) ck.bad("road.ramp_angle", "must be between 0 and 90 degrees");
          ck.positive("road.ramp_speed", road.ramp_speed);
          ck.share("road.ramp_share", road.ramp_share);
        } else if constexpr (std::is_same_v<R, UrbanGridRoad>) {
          if (road.rows < 1 || road.cols < 1 || road.rows * road.cols < 2) {
            ck.bad("road.rows", "and road.cols must give at least two junctions");
          }
          if (road.rows > 10 || road.cols > 10) ck.bad("road.rows", "and road.cols must be at most 10");
          ck.positive("road.block_length", road.block_length);
          ck.positive("road.arm_length", road.arm_length);
          ck.lanes("road.lanes", road.lanes);
          ck.positive("road.speed_limit", road.speed_limit);
          if (road.green_time < 1) ck.bad("road.green_time", "must be at least 1 s");
          if (road.yellow_time < 1) ck.bad("road.yellow_time", "must be at least 1 s");
        } else if constexpr (std::is_same_v<R, CurvesRoad>) {
          if (road.radii.empty()) ck.bad("road.radii", "must list at least one radius");
          for (double r : road.radii) ck.positive("road.radii", r);
          if (!(road.bend_angle > 0 && road.bend_angle <= 180)) ck.bad("road.bend_angle", "must be in (0, 180] degrees");
          ck.positive("road.straight_length", road.straight_length);
          ck.lanes("road.lanes", road.lanes);
          ck.positive("road.speed_limit", road.speed_limit);
          ck.positive("road.lateral_accel", road.lateral_accel);
          ck.positive("road.shape_step", road.shape_step);
        } else if constexpr (std::is_same_v<R, RoundaboutRoad>) {
          if (road.arms < 3 || road.arms > 8) ck.bad("road.arms", "must be between 3 and 8");
          ck.positive("road.radius", road.radius);
          ck.positive("road.arm_length", road.arm_length);
          ck.lanes("road.ring_lanes", road.ring_lanes);
          if (road.ring_lanes > 3) ck.bad("road.ring_lanes", "must be at most 3");
          ck.positive("road.ring_speed", road.ring_speed);
          ck.positive("road.arm_speed", road.arm_speed);
          ck.positive("road.shape_step", road.shape_step);
        } else {
          if (road.config.empty() && road.net.empty()) ck.bad("sumo", "needs 'config' (a .sumocfg) or 'net'");
          if (!road.config.empty() && !road.net.empty()) ck.bad("sumo", "takes 'config' or 'net', not both");
          if (road.step_length && (!(*road.step_length > 0) || !whole_ms(*road.step_length))) {
            ck.bad("sumo.step_length", "must be positive, in whole milliseconds");
          }
        }
      },
      s.road);
}

void validate_traffic(const Scenario& s, const KeyCheck& ck) {
  if (s.family != Family::kSumo) {
    ck.positive("traffic.demand", s.traffic.demand);
    ck.share("traffic.truck_share", s.traffic.truck_share);
    if (!(s.traffic.speed_dev >= 0 && s.traffic.speed_dev < 1)) ck.bad("traffic.speed_dev", "must be in [0, 1)");
    for (const auto& [key, v] : {std::pair<std::string, const VehicleClass*>{"traffic.car", &s.traffic.car},
                                 {"traffic.truck", &s.traffic.truck}}) {
      ck.positive(key + ".length", v->length);
      ck.positive(key + ".width", v->width);
      ck.positive(key + ".accel", v->accel);
      ck.positive(key + ".decel", v->decel);
      if (!(v->emergency_decel >= v->decel)) ck.bad(key + ".emergency_decel", "must be >= decel");
      ck.positive(key + ".max_speed", v->max_speed);
      if (!(v->min_gap >= 0)) ck.bad(key + ".min_gap", "must be >= 0");
    }
  }
}

void validate_stressors(const Stressors& st, const KeyCheck& ck) {
  if (st.drivers.sigma && !(*st.drivers.sigma >= 0 && *st.drivers.sigma <= 1)) {
    ck.bad("stressors.drivers.sigma", "must be between 0 and 1");
  }
  if (st.drivers.tau && !(*st.drivers.tau > 0)) ck.bad("stressors.drivers.tau", "must be positive");
  const auto& lc = st.assertive_lane_changes;
  ck.share("stressors.assertive_lane_changes.share", lc.share);
  ck.positive("stressors.assertive_lane_changes.lc_assertive", lc.lc_assertive);
  if (!(lc.lc_speed_gain >= 0)) ck.bad("stressors.assertive_lane_changes.lc_speed_gain", "must be >= 0");
  ck.share("stressors.assertive_lane_changes.lc_cooperative", lc.lc_cooperative);
  if (!(lc.lc_impatience >= -1 && lc.lc_impatience <= 1)) {
    ck.bad("stressors.assertive_lane_changes.lc_impatience", "must be between -1 and 1");
  }
  if (!(lc.min_gap >= 0)) ck.bad("stressors.assertive_lane_changes.min_gap", "must be >= 0");

  auto event_common = [&](const std::string& key, double rate, double vshare) {
    if (!(rate >= 0)) ck.bad(key + ".rate", "must be >= 0 (events per vehicle-hour)");
    ck.share(key + ".vehicle_share", vshare);
  };
  const auto& hb = st.hard_braking;
  event_common("stressors.hard_braking", hb.rate, hb.vehicle_share);
  ck.range("stressors.hard_braking.decel", hb.decel);
  if (hb.decel.hi > kMaxHardBrakingDecel) ck.bad("stressors.hard_braking.decel", "must be at most 8 m/s^2");
  ck.range("stressors.hard_braking.duration", hb.duration);
  if (!(hb.min_speed >= 0)) ck.bad("stressors.hard_braking.min_speed", "must be >= 0");
  const auto& ab = st.acceleration_bursts;
  event_common("stressors.acceleration_bursts", ab.rate, ab.vehicle_share);
  ck.range("stressors.acceleration_bursts.accel", ab.accel);
  ck.range("stressors.acceleration_bursts.duration", ab.duration);
  if (!(ab.min_gap_ahead >= 0)) ck.bad("stressors.acceleration_bursts.min_gap_ahead", "must be >= 0");
  const auto& ci = st.cut_ins;
  event_common("stressors.cut_ins", ci.rate, ci.vehicle_share);
  ck.range("stressors.cut_ins.gap_behind", ci.gap_behind);
  if (!(ci.min_speed >= 0)) ck.bad("stressors.cut_ins.min_speed", "must be >= 0");
  ck.positive("stressors.cut_ins.duration", ci.duration);
  const auto& row = st.right_of_way_violations;
  event_common("stressors.right_of_way_violations", row.rate, row.vehicle_share);
  ck.positive("stressors.right_of_way_violations.approach_distance", row.approach_distance);
  ck.positive("stressors.right_of_way_violations.duration", row.duration);
}

void validate_ego_events(const Scenario& s, const KeyCheck& ck) {
  const Stressors& st = s.stressors;
  for (std::size_t i = 0; i < st.ego_events.size(); ++i) {
    const EgoEvent& e = st.ego_events[i];
    const std::string k = "stressors.ego_events[" + std::to_string(i) + "]";
    if (!s.ego) ck.bad(k, "needs an ego (key 'ego')");
    if (e.kind != "cut_in" && e.kind != "pull_out" && e.kind != "red_light_runner" && e.kind != "turn_across" &&
        e.kind != "ramp_merge") {
      ck.bad(k + ".kind", "must be cut_in, pull_out, red_light_runner, turn_across or ramp_merge");
    }
    if (!(e.at >= 0)) ck.bad(k + ".at", "must be >= 0");
    if (e.side != "left" && e.side != "right") ck.bad(k + ".side", "must be left or right");
    if (!(e.behind >= 0)) ck.bad(k + ".behind", "must be >= 0");
    if (!(e.gap >= 0)) ck.bad(k + ".gap", "must be >= 0");
    ck.positive(k + ".lane_change_duration", e.lane_change_duration);
    if (!(e.brake_decel >= 0 && e.brake_decel <= 9.0)) ck.bad(k + ".brake_decel", "must be in [0, 9]");
    if (!(e.brake_delay >= 0)) ck.bad(k + ".brake_delay", "must be >= 0");
    ck.positive(k + ".brake_duration", e.brake_duration);
    if (!(e.pre_brake_decel >= 0 && e.pre_brake_decel <= 9.0)) ck.bad(k + ".pre_brake_decel", "must be in [0, 9]");
    if (!(e.pre_brake_duration >= 0 && e.pre_brake_duration <= 20.0)) ck.bad(k + ".pre_brake_duration", "must be in [0, 20] s");
    ck.positive(k + ".trigger_distance", e.trigger_distance);
    if (!(e.runner_speed >= 0 && e.runner_speed <= 30.0)) ck.bad(k + ".runner_speed", "must be in [0, 30] m/s (0 = the approach's limit)");
    if (!(std::fabs(e.arrival_offset) <= 10.0)) ck.bad(k + ".arrival_offset", "must be in [-10, 10] s");
    if (!(e.runner_accel >= 0 && e.runner_accel <= 6.0)) ck.bad(k + ".runner_accel", "must be in [0, 6] m/s^2");
    if (!(e.ahead >= 0 && e.ahead <= 200.0)) ck.bad(k + ".ahead", "must be in [0, 200] m");
    if (!(e.pull_accel > 0 && e.pull_accel <= 6.0)) ck.bad(k + ".pull_accel", "must be in (0, 6] m/s^2");
    if (e.kind == "red_light_runner" && e.route.size() < 2) {
      ck.bad(k + ".route", "needs the crossing approach edge and at least one edge after the junction");
    }
    if (!(e.turn_speed > 0 && e.turn_speed <= 15.0)) ck.bad(k + ".turn_speed", "must be in (0, 15] m/s");
    if (!(e.merge_speed >= 0 && e.merge_speed <= 30.0)) ck.bad(k + ".merge_speed", "must be in [0, 30] m/s");
    if (!(e.merge_accel > 0 && e.merge_accel <= 6.0)) ck.bad(k + ".merge_accel", "must be in (0, 6] m/s^2");
    if (e.kind == "turn_across" && e.route.size() < 2) {
      ck.bad(k + ".route", "needs the oncoming approach edge and the edge it turns into");
    }
    if (e.kind == "ramp_merge" && e.route.size() < 2) {
      ck.bad(k + ".route", "needs the ramp edge and the acceleration lane's edge");
    }
  }
}

}  // namespace

void validate_scenario(const Scenario& s, const std::string& where) {
  const KeyCheck ck{where};
  if (s.name.empty()) ck.bad("name", "must not be empty");
  for (char c : s.name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) {
      ck.bad("name", "may hold only letters, digits, '_', '-' and '.' (it is part of sample ids)");
    }
  }
  if (!(s.duration > 0) || !whole_ms(s.duration)) ck.bad("duration", "must be positive, in whole milliseconds");
  if (!(s.warmup >= 0) || !whole_ms(s.warmup)) ck.bad("warmup", "must be >= 0, in whole milliseconds");

  validate_road(s, ck);
  validate_traffic(s, ck);
  validate_stressors(s.stressors, ck);
  validate_ego_events(s, ck);

  s.perception.validate(where);

  const std::string& a = s.collisions.action;
  if (a != "none" && a != "warn" && a != "teleport" && a != "remove") {
    ck.bad("collisions.action", "must be one of none, warn, teleport, remove");
  }
  if (!(s.collisions.time_to_teleport == -1 || s.collisions.time_to_teleport > 0)) {
    ck.bad("collisions.time_to_teleport", "must be positive or -1 (never)");
  }

  if (s.ego) {
    if (s.ego->id.empty()) ck.bad("ego.id", "must not be empty");
    if (s.ego->depart && !(*s.ego->depart >= 0)) ck.bad("ego.depart", "must be >= 0");
    if (!s.ego->depart && !s.ego->route.empty()) ck.bad("ego.route", "needs ego.depart (the ego is inserted)");
    if (s.family == Family::kSumo && s.ego->depart && s.ego->route.empty()) {
      ck.bad("ego.route", "is needed to insert an ego into an existing SUMO scenario");
    }
  }
}

std::string resolve_path(const std::string& base_dir, const std::string& path) {
  if (path.empty() || base_dir.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

}  // namespace trajfuse::sim
