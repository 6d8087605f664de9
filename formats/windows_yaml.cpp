#include "formats/windows_yaml.hpp"

namespace trajfuse {

void read_window_config(YamlMap& m, WindowConfig& w) {
  m.read("dt", w.dt);
  m.read("history", w.history);
  m.read("horizon", w.horizon);
  m.read("stride", w.stride);
  YamlMap nb = m.child("neighbors");
  nb.read("radius", w.neighbor_radius);
  nb.read("history", w.neighbor_history);
  nb.finish();
  YamlMap r = m.child("regime");
  r.read("stationary_speed", w.regime.stationary_speed);
  r.read("min_heading_step", w.regime.min_heading_step);
  r.read("turn_threshold", w.regime.turn_threshold);
  r.read("accel_threshold", w.regime.accel_threshold);
  r.finish();
  m.finish();
}

}  // namespace trajfuse
