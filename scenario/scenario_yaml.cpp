// Strict reading of scenario YAML files (docs/scenarios.md): start from the
// family's defaults, override what the file says, reject every unknown key.
#include <cctype>
#include <filesystem>

#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"
#include "scenario/scenario.hpp"

namespace trajfuse::sim {

namespace {

// A [lo, hi] list, or one number for a fixed value.
void read_range(YamlMap& m, const std::string& key, Range& r) {
  if (!m.has(key)) return;
  if (m.raw(key).IsScalar()) {
    double v = r.lo;
    m.read(key, v);
    r = {v, v};
    return;
  }
  std::array<double, 2> a{r.lo, r.hi};
  m.read(key, a);
  r = {a[0], a[1]};
}

void read_optional(YamlMap& m, const std::string& key, std::optional<double>& v) {
  if (!m.has(key)) return;
  double x = v.value_or(0.0);
  m.read(key, x);
  v = x;
}

void read_road(YamlMap& m, Road& road) {
  std::visit(
      [&](auto& r) {
        using R = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<R, HighwayRoad>) {
          m.read("length", r.length);
          m.read("lanes", r.lanes);
          m.read("speed_limit", r.speed_limit);
        } else if constexpr (std::is_same_v<R, StopAndGoRoad>) {
          m.read("length", r.length);
          m.read("lanes", r.lanes);
          m.read("speed_limit", r.speed_limit);
          m.read("bottleneck_start", r.bottleneck_start);
          m.read("bottleneck_length", r.bottleneck_length);
          m.read("bottleneck_lanes", r.bottleneck_lanes);
          m.read("bottleneck_speed", r.bottleneck_speed);
        } else if constexpr (std::is_same_v<R, OnrampMergeRoad>) {
          m.read("upstream_length", r.upstream_length);
          m.read("merge_length", r.merge_length);
          m.read("downstream_length", r.downstream_length);
          m.read("lanes", r.lanes);
          m.read("speed_limit", r.speed_limit);
          m.read("ramp_length", r.ramp_length);
          m.read("ramp_angle", r.ramp_angle);
          m.read("ramp_speed", r.ramp_speed);
          m.read("ramp_share", r.ramp_share);
        } else if constexpr (std::is_same_v<R, UrbanGridRoad>) {
          m.read("rows", r.rows);
          m.read("cols", r.cols);
          m.read("block_length", r.block_length);
          m.read("arm_length", r.arm_length);
          m.read("lanes", r.lanes);
          m.read("speed_limit", r.speed_limit);
          m.read("green_time", r.green_time);
          m.read("yellow_time", r.yellow_time);
        } else if constexpr (std::is_same_v<R, CurvesRoad>) {
          m.read("radii", r.radii);
          m.read("bend_angle", r.bend_angle);
          m.read("straight_length", r.straight_length);
          m.read("lanes", r.lanes);
          m.read("speed_limit", r.speed_limit);
          m.read("lateral_accel", r.lateral_accel);
          m.read("shape_step", r.shape_step);
        } else if constexpr (std::is_same_v<R, RoundaboutRoad>) {
          m.read("arms", r.arms);
          m.read("radius", r.radius);
          m.read("arm_length", r.arm_length);
          m.read("ring_lanes", r.ring_lanes);
          m.read("ring_speed", r.ring_speed);
          m.read("arm_speed", r.arm_speed);
          m.read("shape_step", r.shape_step);
        }
      },
      road);
  m.finish();
}

void read_vehicle_class(YamlMap m, VehicleClass& v) {
  m.read("length", v.length);
  m.read("width", v.width);
  m.read("accel", v.accel);
  m.read("decel", v.decel);
  m.read("emergency_decel", v.emergency_decel);
  m.read("max_speed", v.max_speed);
  m.read("min_gap", v.min_gap);
  m.finish();
}

void read_traffic(YamlMap m, Traffic& t) {
  m.read("demand", t.demand);
  m.read("truck_share", t.truck_share);
  m.read("speed_dev", t.speed_dev);
  read_vehicle_class(m.child("car"), t.car);
  read_vehicle_class(m.child("truck"), t.truck);
  m.finish();
}

void read_stressors(YamlMap m, Stressors& st) {
  {
    YamlMap d = m.child("drivers");
    read_optional(d, "sigma", st.drivers.sigma);
    read_optional(d, "tau", st.drivers.tau);
    d.finish();
  }
  {
    YamlMap a = m.child("assertive_lane_changes");
    auto& lc = st.assertive_lane_changes;
    a.read("share", lc.share);
    a.read("lc_assertive", lc.lc_assertive);
    a.read("lc_speed_gain", lc.lc_speed_gain);
    a.read("lc_cooperative", lc.lc_cooperative);
    a.read("lc_impatience", lc.lc_impatience);
    a.read("min_gap", lc.min_gap);
    a.finish();
  }
  {
    YamlMap h = m.child("hard_braking");
    auto& hb = st.hard_braking;
    h.read("rate", hb.rate);
    h.read("vehicle_share", hb.vehicle_share);
    read_range(h, "decel", hb.decel);
    read_range(h, "duration", hb.duration);
    h.read("min_speed", hb.min_speed);
    h.finish();
  }
  {
    YamlMap b = m.child("acceleration_bursts");
    auto& ab = st.acceleration_bursts;
    b.read("rate", ab.rate);
    b.read("vehicle_share", ab.vehicle_share);
    read_range(b, "accel", ab.accel);
    read_range(b, "duration", ab.duration);
    b.read("min_gap_ahead", ab.min_gap_ahead);
    b.finish();
  }
  {
    YamlMap c = m.child("cut_ins");
    auto& ci = st.cut_ins;
    c.read("rate", ci.rate);
    c.read("vehicle_share", ci.vehicle_share);
    read_range(c, "gap_behind", ci.gap_behind);
    c.read("min_speed", ci.min_speed);
    c.read("duration", ci.duration);
    c.finish();
  }
  {
    YamlMap r = m.child("right_of_way_violations");
    auto& row = st.right_of_way_violations;
    r.read("rate", row.rate);
    r.read("vehicle_share", row.vehicle_share);
    r.read("approach_distance", row.approach_distance);
    r.read("duration", row.duration);
    r.finish();
  }
  if (m.has("ego_events")) {
    const YAML::Node list = m.raw("ego_events");
    if (!list.IsNull() && !list.IsSequence()) m.fail("ego_events", "must be a list of events");
    for (std::size_t i = 0; list.IsSequence() && i < list.size(); ++i) {
      YamlMap e(list[i], m.file(), m.key_path("ego_events") + "[" + std::to_string(i) + "]");
      EgoEvent ev;
      e.read("kind", ev.kind);
      e.read("at", ev.at);
      e.read("side", ev.side);
      e.read("behind", ev.behind);
      e.read("speed_delta", ev.speed_delta);
      e.read("gap", ev.gap);
      e.read("lane_change_duration", ev.lane_change_duration);
      e.read("cut_speed_delta", ev.cut_speed_delta);
      e.read("brake_decel", ev.brake_decel);
      e.read("brake_delay", ev.brake_delay);
      e.read("brake_duration", ev.brake_duration);
      e.read("pre_brake_decel", ev.pre_brake_decel);
      e.read("pre_brake_duration", ev.pre_brake_duration);
      e.read("free_approach", ev.free_approach);
      e.read("ahead", ev.ahead);
      e.read("pull_accel", ev.pull_accel);
      e.read("route", ev.route);
      e.read("trigger_distance", ev.trigger_distance);
      e.read("runner_speed", ev.runner_speed);
      e.read("arrival_offset", ev.arrival_offset);
      e.read("runner_accel", ev.runner_accel);
      e.read("turn_speed", ev.turn_speed);
      e.read("merge_speed", ev.merge_speed);
      e.read("merge_accel", ev.merge_accel);
      e.finish();
      st.ego_events.push_back(std::move(ev));
    }
  }
  m.finish();
}

// ego.speed_profile (docs/scenarios.md); every range is checked here, where
// the error can still name the file and line.
EgoSpeedProfile read_ego_speed_profile(YamlMap m) {
  EgoSpeedProfile p;
  read_range(m, "speed", p.speed);
  m.read("stop_share", p.stop_share);
  read_range(m, "accel", p.accel);
  read_range(m, "decel", p.decel);
  read_range(m, "hold", p.hold);
  m.finish();
  auto check = [&](const std::string& key, const Range& r, double min_lo, bool positive) {
    if (!(r.lo <= r.hi) || !(r.lo >= min_lo) || (positive && !(r.lo > 0))) {
      m.fail(key, positive ? "must be [lo, hi] with 0 < lo <= hi" : "must be [lo, hi] with 0 <= lo <= hi");
    }
  };
  check("speed", p.speed, 0.0, false);
  check("accel", p.accel, 0.0, true);
  check("decel", p.decel, 0.0, true);
  check("hold", p.hold, 0.0, true);  // > 0: every phase takes time
  if (p.speed.hi > 70.0) m.fail("speed", "must be at most 70 m/s");
  if (p.decel.hi > 9.0) m.fail("decel", "must be at most 9 m/s^2");
  if (!(p.stop_share >= 0.0 && p.stop_share <= 1.0)) m.fail("stop_share", "must be between 0 and 1");
  return p;
}

void read_external(YamlMap m, ExternalScenario& e, const std::string& base_dir) {
  m.read("config", e.config);
  m.read("net", e.net);
  m.read("routes", e.routes);
  m.read("additional", e.additional);
  read_optional(m, "step_length", e.step_length);
  m.read("args", e.args);
  m.finish();
  auto must_exist = [&](const std::string& key, const std::string& file) {
    if (file.empty()) return;
    const std::string p = resolve_path(base_dir, file);
    if (!std::filesystem::is_regular_file(p)) m.fail(key, "names a file that does not exist: " + p);
  };
  must_exist("config", e.config);
  must_exist("net", e.net);
  for (const auto& r : e.routes) must_exist("routes", r);
  for (const auto& a : e.additional) must_exist("additional", a);
}

Scenario from_node(const YAML::Node& node, const std::string& name, const std::string& base_dir) {
  YamlMap root(node, name, "");
  std::string family = root.has("sumo") && !root.has("family") ? "sumo" : "";
  if (!root.has("family") && family.empty()) root.fail("family", "is required (highway, stop_and_go, ...)");
  root.read("family", family);
  Family fam;
  try {
    fam = family_from_name(family);
  } catch (const InputError& e) {
    root.fail("family", e.what());
  }
  Scenario s = default_scenario(fam);
  s.file = name;
  s.base_dir = base_dir;

  if (fam == Family::kSumo && !root.has("name")) {
    // An existing scenario is named after its file, as on the command line.
    s.name = std::filesystem::path(name).stem().string();
    for (char& c : s.name) {
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
    }
  }
  root.read("name", s.name);
  root.read("description", s.description);
  root.read("duration", s.duration);
  root.read("warmup", s.warmup);

  if (fam == Family::kSumo) {
    if (root.has("road")) root.fail("road", "does not apply to an existing SUMO scenario (family sumo)");
    if (root.has("traffic")) root.fail("traffic", "does not apply to an existing SUMO scenario (family sumo)");
    ExternalScenario e;
    read_external(root.child("sumo"), e, base_dir);
    s.road = std::move(e);
  } else {
    if (root.has("sumo")) root.fail("sumo", "applies only to family sumo");
    YamlMap road = root.child("road");
    read_road(road, s.road);
    read_traffic(root.child("traffic"), s.traffic);
  }
  read_stressors(root.child("stressors"), s.stressors);

  {
    YamlMap p = root.child("perception");
    p.read("position_sigma", s.perception.position_sigma);
    p.read("drop_probability", s.perception.drop_probability);
    p.read("latency", s.perception.latency);
    p.finish();
  }
  {
    YamlMap c = root.child("collisions");
    c.read("action", s.collisions.action);
    c.read("check_junctions", s.collisions.check_junctions);
    c.read("time_to_teleport", s.collisions.time_to_teleport);
    c.finish();
  }
  if (root.has("ego") && !root.raw("ego").IsNull()) {
    YamlMap e = root.child("ego");
    Ego ego;
    e.read("id", ego.id);
    read_optional(e, "depart", ego.depart);
    e.read("route", ego.route);
    e.read("type", ego.type);
    if (e.has("speed_profile")) ego.speed_profile = read_ego_speed_profile(e.child("speed_profile"));
    if (e.has("sample_radius")) {
      read_optional(e, "sample_radius", ego.sample_radius);
      if (!(*ego.sample_radius > 0)) e.fail("sample_radius", "must be positive (m)");
    }
    e.finish();
    s.ego = std::move(ego);
  } else if (root.has("ego")) {
    root.raw("ego");
  }
  root.finish();
  validate_scenario(s, name);
  return s;
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  const std::string base = std::filesystem::absolute(path).parent_path().string();
  return from_node(load_yaml_file(path), path, base);
}

Scenario scenario_from_yaml(const std::string& text, const std::string& name, const std::string& base_dir) {
  return from_node(load_yaml_text(text, name), name, base_dir);
}

Scenario scenario_from_node(const YAML::Node& node, const std::string& name, const std::string& base_dir) {
  return from_node(node, name, base_dir);
}

}  // namespace trajfuse::sim
