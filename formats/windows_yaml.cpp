#include "formats/windows_yaml.hpp"

#include "predictor/config_keys.hpp"

namespace trajfuse {

void read_window_config(YamlMap& m, WindowConfig& w) {
  // The rules of these keys depend on each other and on the perception block:
  // WindowConfig::validate checks them once the whole config is read.
  ConfigKeys keys;
  keys.add("dt", w.dt)
      .add("history", w.history)
      .add("horizon", w.horizon)
      .add("stride", w.stride)
      .add("neighbors.radius", w.neighbor_radius)
      .add("neighbors.history", w.neighbor_history)
      .add("regime.stationary_speed", w.regime.stationary_speed)
      .add("regime.min_heading_step", w.regime.min_heading_step)
      .add("regime.turn_threshold", w.regime.turn_threshold)
      .add("regime.accel_threshold", w.regime.accel_threshold);
  keys.read_into(m);
  m.finish();
}

}  // namespace trajfuse
