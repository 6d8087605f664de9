#pragma once
// Harness settings shared by every scenario (configs/sim.yaml): SUMO stepping,
// the recorder's sampling period, the windows and the map context. The
// defaults below are the one place they are defined in code; the YAML file
// states them again and a test checks that the two agree.
#include <nlohmann/json.hpp>
#include <string>

#include "formats/windows.hpp"

namespace trajfuse::sim {

struct MapConfig {
  double range = 50.0;         // m of lanes ahead of the vehicle, along every successor
  double point_spacing = 2.0;  // m between centreline points
};

struct SimConfig {
  double step_length = 0.1;   // s, SUMO's step (--step-length)
  std::string sumo_home = "/usr/share/sumo";  // SUMO_HOME when the environment has none
  // s a lane change takes (SUMO --lanechange.duration); 0 = SUMO's instant
  // jump, which would look like a 3 m sideways step in 0.1 s.
  double lane_change_duration = 3.0;
  double record_period = 0.5;  // s between recorded points, a whole number of steps
  WindowConfig windows;
  MapConfig map;

  // Throws InputError naming `where` and the key path.
  void validate(const std::string& where) const;
};

SimConfig load_sim_config(const std::string& path);
SimConfig sim_config_from_yaml(const std::string& text, const std::string& name);
nlohmann::ordered_json sim_config_to_json(const SimConfig& c);

}  // namespace trajfuse::sim
