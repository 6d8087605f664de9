#include "closedloop/closed_loop_config.hpp"

#include <cmath>

#include "formats/time_ms.hpp"
#include "predictor/config_keys.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {

// The planner's keys with the rule each value obeys; the rules between keys
// follow in PlannerConfig::validate().
void declare_planner_keys(ConfigKeys& k, PlannerConfig& pl) {
  k.add("planner.desired_speed", pl.desired_speed,
        {rule([](double x) { return x >= 0; }, "must be >= 0 (0 = the lane's speed limit)")})
      .add("planner.speed_gain", pl.speed_gain, {positive()})
      .add("planner.max_accel", pl.max_accel, {positive()})
      .add("planner.comfort_decel", pl.comfort_decel, {positive()})
      .add("planner.emergency_decel", pl.emergency_decel)
      .add("planner.accel_set", pl.accel_set)
      .add("planner.horizon", pl.horizon, {at_least(1)})
      .add("planner.stop_margin", pl.stop_margin, {non_negative()})
      .add("planner.lookahead_path", pl.lookahead_path, {positive()})
      .add("planner.check_substeps", pl.check_substeps, {between(1, 50)})
      .add("planner.signal_passed_margin", pl.signal_passed_margin, {non_negative()})
      .add("planner.stand_distance", pl.stand_distance, {non_negative()})
      .add("planner.signal_brake_fraction", pl.signal_brake_fraction,
           {rule([](double x) { return x > 0 && x <= 1; }, "must be in (0, 1] (a fraction of planner.comfort_decel)")});
}

// Every key of configs/closed_loop.yaml but the planner's and the warnings'.
void declare_keys(ConfigKeys& k, ClosedLoopConfig& c) {
  const ValueRule ms_period =
      rule([](double x) { return x > 0 && aligned_to_ms(x); }, "must be positive and a whole number of milliseconds");
  k.add("tick", c.tick, {ms_period})
      .add("control_step", c.control_step, {ms_period})
      .add("hard_brake_threshold", c.hard_brake_threshold, {rule([](double x) { return x < 0; }, "must be negative")})
      .add("sumo.ssm", c.ssm)
      .add("sumo.ssm_range", c.ssm_range, {positive()})
      .add("sumo.ssm_without_pet", c.ssm_without_pet)
      .add("sumo.ssm_off", c.ssm_off)
      .add("sumo.collision_mingap_factor", c.collision_mingap_factor, {non_negative()});
}

ClosedLoopConfig from_node(const YAML::Node& node, const std::string& name) {
  ClosedLoopConfig c;
  ConfigKeys keys;
  declare_planner_keys(keys, c.planner);
  declare_keys(keys, c);
  keys.add_section("warnings", [&c](YamlMap& w) { read_warning_config(w, c.warnings); });
  keys.read(node, name);
  c.validate(name);
  return c;
}

}  // namespace

void PlannerConfig::validate(const std::string& where) const {
  PlannerConfig copy = *this;
  ConfigKeys keys;
  declare_planner_keys(keys, copy);
  keys.validate(where);
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key 'planner." + key + "' " + what);
  };
  if (!(emergency_decel >= comfort_decel)) bad("emergency_decel", "must be >= planner.comfort_decel");
  for (double a : accel_set) {
    if (!std::isfinite(a) || a > max_accel || a < -emergency_decel) {
      bad("accel_set", "entries must lie in [-emergency_decel, max_accel]");
    }
  }
}

void ClosedLoopConfig::validate(const std::string& where) const {
  planner.validate(where);
  ClosedLoopConfig copy = *this;
  ConfigKeys keys;
  declare_keys(keys, copy);
  keys.validate(where);
  if (to_ms(tick) % to_ms(control_step) != 0) {
    throw InputError(where + ": key 'tick' must be a whole number of control steps");
  }
  warnings.validate(where);
}

ClosedLoopConfig load_closed_loop_config(const std::string& path) {
  if (path.empty()) return ClosedLoopConfig{};
  return from_node(load_yaml_file(path), path);
}

ClosedLoopConfig closed_loop_config_from_yaml(const std::string& text, const std::string& name) {
  return from_node(load_yaml_text(text, name), name);
}

nlohmann::ordered_json closed_loop_config_to_json(const ClosedLoopConfig& c) {
  nlohmann::ordered_json j;
  const auto& p = c.planner;
  j["planner"] = {{"desired_speed", p.desired_speed}, {"speed_gain", p.speed_gain},
                  {"max_accel", p.max_accel},         {"comfort_decel", p.comfort_decel},
                  {"emergency_decel", p.emergency_decel}, {"accel_set", p.accel_set},
                  {"horizon", p.horizon},             {"stop_margin", p.stop_margin},
                  {"lookahead_path", p.lookahead_path}, {"check_substeps", p.check_substeps},
                  {"signal_passed_margin", p.signal_passed_margin}, {"stand_distance", p.stand_distance},
                  {"signal_brake_fraction", p.signal_brake_fraction}};
  j["tick"] = c.tick;
  j["control_step"] = c.control_step;
  j["hard_brake_threshold"] = c.hard_brake_threshold;
  j["warnings"] = warning_config_to_json(c.warnings);
  j["sumo"] = {{"ssm", c.ssm},
               {"ssm_range", c.ssm_range},
               {"ssm_without_pet", c.ssm_without_pet},
               {"ssm_off", c.ssm_off},
               {"collision_mingap_factor", c.collision_mingap_factor}};
  return j;
}

}  // namespace trajfuse::sim
