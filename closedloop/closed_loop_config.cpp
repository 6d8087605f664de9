#include "closedloop/closed_loop_config.hpp"

#include <cmath>

#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {

bool whole_ms(double seconds) {
  const double ms = seconds * 1000.0;
  return std::isfinite(ms) && std::abs(ms - std::round(ms)) <= 1e-6;
}

ClosedLoopConfig from_node(const YAML::Node& node, const std::string& name) {
  ClosedLoopConfig c;
  YamlMap root(node, name, "");
  {
    YamlMap p = root.child("planner");
    auto& pl = c.planner;
    p.read("desired_speed", pl.desired_speed);
    p.read("speed_gain", pl.speed_gain);
    p.read("max_accel", pl.max_accel);
    p.read("comfort_decel", pl.comfort_decel);
    p.read("emergency_decel", pl.emergency_decel);
    p.read("accel_set", pl.accel_set);
    p.read("horizon", pl.horizon);
    p.read("stop_margin", pl.stop_margin);
    p.read("lookahead_path", pl.lookahead_path);
    p.read("check_substeps", pl.check_substeps);
    p.read("signal_passed_margin", pl.signal_passed_margin);
    p.read("stand_distance", pl.stand_distance);
    p.read("signal_brake_fraction", pl.signal_brake_fraction);
    p.finish();
  }
  root.read("tick", c.tick);
  root.read("control_step", c.control_step);
  root.read("hard_brake_threshold", c.hard_brake_threshold);
  {
    YamlMap w = root.child("warnings");
    read_warning_config(w, c.warnings);
  }
  {
    YamlMap s = root.child("sumo");
    s.read("ssm", c.ssm);
    s.read("ssm_range", c.ssm_range);
    s.read("ssm_without_pet", c.ssm_without_pet);
    s.read("ssm_off", c.ssm_off);
    s.read("collision_mingap_factor", c.collision_mingap_factor);
    s.finish();
  }
  root.finish();
  c.validate(name);
  return c;
}

}  // namespace

void PlannerConfig::validate(const std::string& where) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key 'planner." + key + "' " + what);
  };
  if (!(desired_speed >= 0)) bad("desired_speed", "must be >= 0 (0 = the lane's speed limit)");
  if (!(speed_gain > 0)) bad("speed_gain", "must be positive");
  if (!(max_accel > 0)) bad("max_accel", "must be positive");
  if (!(comfort_decel > 0)) bad("comfort_decel", "must be positive");
  if (!(emergency_decel >= comfort_decel)) bad("emergency_decel", "must be >= planner.comfort_decel");
  for (double a : accel_set) {
    if (!std::isfinite(a) || a > max_accel || a < -emergency_decel) {
      bad("accel_set", "entries must lie in [-emergency_decel, max_accel]");
    }
  }
  if (horizon < 1) bad("horizon", "must be >= 1");
  if (!(stop_margin >= 0)) bad("stop_margin", "must be >= 0");
  if (!(lookahead_path > 0)) bad("lookahead_path", "must be positive");
  if (check_substeps < 1 || check_substeps > 50) bad("check_substeps", "must be between 1 and 50");
  if (!(signal_passed_margin >= 0)) bad("signal_passed_margin", "must be >= 0");
  if (!(stand_distance >= 0)) bad("stand_distance", "must be >= 0");
  if (!(signal_brake_fraction > 0 && signal_brake_fraction <= 1)) {
    bad("signal_brake_fraction", "must be in (0, 1] (a fraction of planner.comfort_decel)");
  }
}

void ClosedLoopConfig::validate(const std::string& where) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key '" + key + "' " + what);
  };
  planner.validate(where);
  if (!(tick > 0) || !whole_ms(tick)) bad("tick", "must be positive and a whole number of milliseconds");
  if (!(control_step > 0) || !whole_ms(control_step)) {
    bad("control_step", "must be positive and a whole number of milliseconds");
  }
  if (std::llround(tick * 1000.0) % std::llround(control_step * 1000.0) != 0) {
    bad("tick", "must be a whole number of control steps");
  }
  if (!(hard_brake_threshold < 0)) bad("hard_brake_threshold", "must be negative");
  warnings.validate(where);
  if (!(ssm_range > 0)) bad("sumo.ssm_range", "must be positive");
  if (!(collision_mingap_factor >= 0)) bad("sumo.collision_mingap_factor", "must be >= 0");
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
