#include "scenario/sim_config.hpp"

#include <cmath>

#include "formats/windows_yaml.hpp"
#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {

bool whole_ms(double seconds) {
  const double ms = seconds * 1000.0;
  return std::abs(ms - std::round(ms)) <= 1e-6;
}

SimConfig from_node(const YAML::Node& node, const std::string& name) {
  SimConfig c;
  YamlMap root(node, name, "");

  YamlMap sumo = root.child("sumo");
  sumo.read("step_length", c.step_length);
  sumo.read("home", c.sumo_home);
  sumo.read("lane_change_duration", c.lane_change_duration);
  sumo.finish();

  YamlMap rec = root.child("recording");
  rec.read("period", c.record_period);
  rec.finish();

  YamlMap win = root.child("windows");
  read_window_config(win, c.windows);

  YamlMap map = root.child("map");
  map.read("range", c.map.range);
  map.read("point_spacing", c.map.point_spacing);
  map.finish();

  root.finish();
  c.validate(name);
  return c;
}

}  // namespace

void SimConfig::validate(const std::string& where) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key '" + key + "' " + what);
  };
  if (!(step_length > 0) || !whole_ms(step_length)) {
    bad("sumo.step_length", "must be positive and a whole number of milliseconds");
  }
  if (!(record_period > 0) || !whole_ms(record_period)) {
    bad("recording.period", "must be positive and a whole number of milliseconds");
  }
  if (!(lane_change_duration >= 0)) bad("sumo.lane_change_duration", "must be >= 0");
  const auto step_ms = std::llround(step_length * 1000.0);
  const auto period_ms = std::llround(record_period * 1000.0);
  if (period_ms % step_ms != 0) bad("recording.period", "must be a whole number of SUMO steps");
  windows.validate(where);
  const auto dt_ms = std::llround(windows.dt * 1000.0);
  const auto stride_ms = std::llround(windows.stride * 1000.0);
  if (dt_ms % period_ms != 0) bad("windows.dt", "must be a whole number of recording periods");
  if (stride_ms % period_ms != 0) bad("windows.stride", "must be a whole number of recording periods");
  if (!(map.range >= 0)) bad("map.range", "must be >= 0");
  if (!(map.point_spacing > 0)) bad("map.point_spacing", "must be positive");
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
