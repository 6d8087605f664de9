// Strict reading of scenario YAML files (docs/scenarios.md): start from the
// family's defaults, override what the file says, reject every unknown key.
#include <cctype>
#include <filesystem>

#include "predictor/config_keys.hpp"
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

// The road keys of the family the scenario names: another family's key is unknown.
void declare_road(ConfigKeys& k, Road& road) {
  std::visit(
      [&](auto& r) {
        using R = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<R, HighwayRoad>) {
          k.add("road.length", r.length);
          k.add("road.lanes", r.lanes);
          k.add("road.speed_limit", r.speed_limit);
        } else if constexpr (std::is_same_v<R, StopAndGoRoad>) {
          k.add("road.length", r.length);
          k.add("road.lanes", r.lanes);
          k.add("road.speed_limit", r.speed_limit);
          k.add("road.bottleneck_start", r.bottleneck_start);
          k.add("road.bottleneck_length", r.bottleneck_length);
          k.add("road.bottleneck_lanes", r.bottleneck_lanes);
          k.add("road.bottleneck_speed", r.bottleneck_speed);
        } else if constexpr (std::is_same_v<R, OnrampMergeRoad>) {
          k.add("road.upstream_length", r.upstream_length);
          k.add("road.merge_length", r.merge_length);
          k.add("road.downstream_length", r.downstream_length);
          k.add("road.lanes", r.lanes);
          k.add("road.speed_limit", r.speed_limit);
          k.add("road.ramp_length", r.ramp_length);
          k.add("road.ramp_angle", r.ramp_angle);
          k.add("road.ramp_speed", r.ramp_speed);
          k.add("road.ramp_share", r.ramp_share);
        } else if constexpr (std::is_same_v<R, UrbanGridRoad>) {
          k.add("road.rows", r.rows);
          k.add("road.cols", r.cols);
          k.add("road.block_length", r.block_length);
          k.add("road.arm_length", r.arm_length);
          k.add("road.lanes", r.lanes);
          k.add("road.speed_limit", r.speed_limit);
          k.add("road.green_time", r.green_time);
          k.add("road.yellow_time", r.yellow_time);
        } else if constexpr (std::is_same_v<R, CurvesRoad>) {
          k.add("road.radii", r.radii);
          k.add("road.bend_angle", r.bend_angle);
          k.add("road.straight_length", r.straight_length);
          k.add("road.lanes", r.lanes);
          k.add("road.speed_limit", r.speed_limit);
          k.add("road.lateral_accel", r.lateral_accel);
          k.add("road.shape_step", r.shape_step);
        } else if constexpr (std::is_same_v<R, RoundaboutRoad>) {
          k.add("road.arms", r.arms);
          k.add("road.radius", r.radius);
          k.add("road.arm_length", r.arm_length);
          k.add("road.ring_lanes", r.ring_lanes);
          k.add("road.ring_speed", r.ring_speed);
          k.add("road.arm_speed", r.arm_speed);
          k.add("road.shape_step", r.shape_step);
        }
      },
      road);
}

void declare_vehicle_class(ConfigKeys& k, const std::string& p, VehicleClass& v) {
  k.add(p + "length", v.length)
      .add(p + "width", v.width)
      .add(p + "accel", v.accel)
      .add(p + "decel", v.decel)
      .add(p + "emergency_decel", v.emergency_decel)
      .add(p + "max_speed", v.max_speed)
      .add(p + "min_gap", v.min_gap);
}

void declare_traffic(ConfigKeys& k, Traffic& t) {
  k.add("traffic.demand", t.demand).add("traffic.truck_share", t.truck_share).add("traffic.speed_dev", t.speed_dev);
  declare_vehicle_class(k, "traffic.car.", t.car);
  declare_vehicle_class(k, "traffic.truck.", t.truck);
}

ConfigKeys::CustomRead range_of(Range& r) {
  return [&r](YamlMap& m, const std::string& key) { read_range(m, key, r); };
}

ConfigKeys::CustomRead optional_of(std::optional<double>& v) {
  return [&v](YamlMap& m, const std::string& key) { read_optional(m, key, v); };
}

void declare_ego_event(ConfigKeys& k, EgoEvent& ev) {
  k.add("kind", ev.kind)
      .add("at", ev.at)
      .add("side", ev.side)
      .add("behind", ev.behind)
      .add("speed_delta", ev.speed_delta)
      .add("gap", ev.gap)
      .add("lane_change_duration", ev.lane_change_duration)
      .add("cut_speed_delta", ev.cut_speed_delta)
      .add("brake_decel", ev.brake_decel)
      .add("brake_delay", ev.brake_delay)
      .add("brake_duration", ev.brake_duration)
      .add("pre_brake_decel", ev.pre_brake_decel)
      .add("pre_brake_duration", ev.pre_brake_duration)
      .add("free_approach", ev.free_approach)
      .add("ahead", ev.ahead)
      .add("pull_accel", ev.pull_accel)
      .add("route", ev.route)
      .add("trigger_distance", ev.trigger_distance)
      .add("runner_speed", ev.runner_speed)
      .add("arrival_offset", ev.arrival_offset)
      .add("runner_accel", ev.runner_accel)
      .add("turn_speed", ev.turn_speed)
      .add("merge_speed", ev.merge_speed)
      .add("merge_accel", ev.merge_accel);
}

void declare_stressors(ConfigKeys& k, Stressors& st) {
  const std::string p = "stressors.";
  k.add_custom(p + "drivers.sigma", optional_of(st.drivers.sigma)).add_custom(p + "drivers.tau", optional_of(st.drivers.tau));
  auto& lc = st.assertive_lane_changes;
  const std::string a = p + "assertive_lane_changes.";
  k.add(a + "share", lc.share)
      .add(a + "lc_assertive", lc.lc_assertive)
      .add(a + "lc_speed_gain", lc.lc_speed_gain)
      .add(a + "lc_cooperative", lc.lc_cooperative)
      .add(a + "lc_impatience", lc.lc_impatience)
      .add(a + "min_gap", lc.min_gap);
  auto& hb = st.hard_braking;
  const std::string h = p + "hard_braking.";
  k.add(h + "rate", hb.rate)
      .add(h + "vehicle_share", hb.vehicle_share)
      .add_custom(h + "decel", range_of(hb.decel))
      .add_custom(h + "duration", range_of(hb.duration))
      .add(h + "min_speed", hb.min_speed);
  auto& ab = st.acceleration_bursts;
  const std::string b = p + "acceleration_bursts.";
  k.add(b + "rate", ab.rate)
      .add(b + "vehicle_share", ab.vehicle_share)
      .add_custom(b + "accel", range_of(ab.accel))
      .add_custom(b + "duration", range_of(ab.duration))
      .add(b + "min_gap_ahead", ab.min_gap_ahead);
  auto& ci = st.cut_ins;
  const std::string c = p + "cut_ins.";
  k.add(c + "rate", ci.rate)
      .add(c + "vehicle_share", ci.vehicle_share)
      .add_custom(c + "gap_behind", range_of(ci.gap_behind))
      .add(c + "min_speed", ci.min_speed)
      .add(c + "duration", ci.duration);
  auto& row = st.right_of_way_violations;
  const std::string r = p + "right_of_way_violations.";
  k.add(r + "rate", row.rate)
      .add(r + "vehicle_share", row.vehicle_share)
      .add(r + "approach_distance", row.approach_distance)
      .add(r + "duration", row.duration);
  k.add_list(p + "ego_events",
             [&st](ConfigKeys& e, const ConfigKeys::EntryInfo&) { declare_ego_event(e, st.ego_events.emplace_back()); },
             {"must be a list of events", 0, ""});
}

// ego.speed_profile (docs/scenarios.md); every range is checked here, where
// the error can still name the file and line.
EgoSpeedProfile read_ego_speed_profile(YamlMap m) {
  EgoSpeedProfile p;
  ConfigKeys k;
  k.add_custom("speed", range_of(p.speed))
      .add("stop_share", p.stop_share)
      .add_custom("accel", range_of(p.accel))
      .add_custom("decel", range_of(p.decel))
      .add_custom("hold", range_of(p.hold));
  k.read_into(m);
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

// The ego (absent or null: none): its speed profile and sample radius are
// checked where they stand.
void read_ego(YamlMap& root, const std::string& key, std::optional<Ego>& out) {
  if (!root.has(key) || root.raw(key).IsNull()) return;
  YamlMap e = root.child(key);
  Ego ego;
  ConfigKeys k;
  k.add("id", ego.id)
      .add_custom("depart", optional_of(ego.depart))
      .add("route", ego.route)
      .add("type", ego.type)
      .add_custom("speed_profile",
                  [&ego](YamlMap& m, const std::string& sp) {
                    if (m.has(sp)) ego.speed_profile = read_ego_speed_profile(m.child(sp));
                  })
      .add_custom("sample_radius", [&ego](YamlMap& m, const std::string& r) {
        if (!m.has(r)) return;
        read_optional(m, r, ego.sample_radius);
        if (!(*ego.sample_radius > 0)) m.fail(r, "must be positive (m)");
      });
  k.read_into(e);
  e.finish();
  out = std::move(ego);
}

void read_external(YamlMap m, ExternalScenario& e, const std::string& base_dir) {
  ConfigKeys k;
  k.add("config", e.config)
      .add("net", e.net)
      .add("routes", e.routes)
      .add("additional", e.additional)
      .add_custom("step_length", optional_of(e.step_length))
      .add("args", e.args);
  k.read_into(m);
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
  // The family is read first: it decides the defaults and which road keys exist.
  ConfigKeys k;
  k.add("name", s.name).add("description", s.description).add("duration", s.duration).add("warmup", s.warmup);
  if (fam == Family::kSumo) {
    k.add_check("", [](YamlMap& m) {
      if (m.has("road")) m.fail("road", "does not apply to an existing SUMO scenario (family sumo)");
      if (m.has("traffic")) m.fail("traffic", "does not apply to an existing SUMO scenario (family sumo)");
    });
    k.add_section("sumo", [&s, &base_dir](YamlMap& m) {
      ExternalScenario e;
      read_external(m, e, base_dir);
      s.road = std::move(e);
    });
  } else {
    k.add_check("", [](YamlMap& m) {
      if (m.has("sumo")) m.fail("sumo", "applies only to family sumo");
    });
    declare_road(k, s.road);
    declare_traffic(k, s.traffic);
  }
  declare_stressors(k, s.stressors);
  k.add("perception.position_sigma", s.perception.position_sigma)
      .add("perception.drop_probability", s.perception.drop_probability)
      .add("perception.latency", s.perception.latency)
      .add("collisions.action", s.collisions.action)
      .add("collisions.check_junctions", s.collisions.check_junctions)
      .add("collisions.time_to_teleport", s.collisions.time_to_teleport)
      .add_custom("ego", [&s](YamlMap& m, const std::string& key) { read_ego(m, key, s.ego); });
  k.read_into(root);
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
