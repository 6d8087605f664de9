#include "scenario/sim_config.hpp"

#include "formats/time_ms.hpp"
#include "formats/windows_yaml.hpp"
#include "predictor/config_keys.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {

// Every key of configs/sim.yaml with the rule its value obeys; the rules
// between keys (periods that divide each other) follow in validate().
void declare_keys(ConfigKeys& k, SimConfig& c) {
  const ValueRule ms_period =
      rule([](double x) { return x > 0 && aligned_to_ms(x); }, "must be positive and a whole number of milliseconds");
  k.add("sumo.step_length", c.step_length, {ms_period})
      .add("sumo.home", c.sumo_home)
      .add("sumo.lane_change_duration", c.lane_change_duration, {non_negative()})
      .add("recording.period", c.record_period, {ms_period})
      .add("map.range", c.map.range, {non_negative()})
      .add("map.point_spacing", c.map.point_spacing, {positive()});
}

SimConfig from_node(const YAML::Node& node, const std::string& name) {
  SimConfig c;
  ConfigKeys keys;
  declare_keys(keys, c);
  keys.add_section("windows", [&c](YamlMap& win) { read_window_config(win, c.windows); });
  keys.read(node, name);
  c.validate(name);
  return c;
}

}  // namespace

void SimConfig::validate(const std::string& where) const {
  SimConfig copy = *this;
  ConfigKeys keys;
  declare_keys(keys, copy);
  keys.validate(where);
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key '" + key + "' " + what);
  };
  const auto step_ms = to_ms(step_length);
  const auto period_ms = to_ms(record_period);
  // A step longer than the period is no divisor of it (and its milliseconds might not fit the integer).
  if (step_length > record_period || period_ms % step_ms != 0) {
    bad("recording.period", "must be a whole number of SUMO steps");
  }
  windows.validate(where);
  if (to_ms(windows.dt) % period_ms != 0) bad("windows.dt", "must be a whole number of recording periods");
  if (to_ms(windows.stride) % period_ms != 0) bad("windows.stride", "must be a whole number of recording periods");
}

SimConfig load_sim_config(const std::string& path) { return from_node(load_yaml_file(path), path); }

SimConfig sim_config_from_yaml(const std::string& text, const std::string& name) {
  return from_node(load_yaml_text(text, name), name);
}

nlohmann::ordered_json sim_config_to_json(const SimConfig& c) {
  nlohmann::ordered_json j;
  j["sumo"] = {{"step_length", c.step_length}, {"home", c.sumo_home},
               {"lane_change_duration", c.lane_change_duration}};
  j["recording"] = {{"period", c.record_period}};
  j["windows"] = window_config_to_json(c.windows);
  j["map"] = {{"range", c.map.range}, {"point_spacing", c.map.point_spacing}};
  return j;
}

}  // namespace trajfuse::sim
