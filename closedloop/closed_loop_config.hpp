#pragma once
// Settings of a closed-loop run (configs/closed_loop.yaml, docs/scenarios.md
// "Closed loop"): the ego's planner, the tick and control periods, the
// hard-braking threshold, the warning geometry and SUMO's collision and SSM
// options. The defaults below are the one place they are defined in code; the
// YAML file states them again and a test checks that the two agree.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/warnings.hpp"

namespace trajfuse::sim {

inline constexpr const char* kClosedLoopConfigFormat = "trajfuse.closed_loop_config/1";

struct PlannerConfig {
  double desired_speed = 0.0;    // m/s; 0 = the speed limit of the ego's current lane
  double speed_gain = 1.0;       // 1/s: speed tracking a = gain x (desired - v)
  double max_accel = 2.0;        // m/s^2, the strongest acceleration the ego asks for
  double comfort_decel = 3.0;    // m/s^2, speed tracking and signal stops
  double emergency_decel = 8.0;  // m/s^2, the hardest braking on a warning
  // m/s^2, constant accelerations tried (below the nominal one) when the
  // nominal plan conflicts with a predicted future; -emergency_decel is
  // always tried last.
  std::vector<double> accel_set = {1.0, 0.0, -1.0, -2.0, -3.0, -4.0, -6.0};
  int horizon = 6;               // ticks planned and checked (<= the predictor's horizon)
  double stop_margin = 1.0;      // m short of a stop line the ego aims to stand
  double lookahead_path = 150.0; // m of route lanes ahead the plan may use
  // The planner checks a candidate plan against the others' predicted futures
  // at this many points per tick, both interpolated linearly between ticks:
  // a car crossing the ego's path at 14 m/s clears it in about half a tick,
  // so a check at the ticks alone can pass a plan that runs into it.
  // Warnings keep method.md 10's rule (the ticks). 1 = ticks only.
  int check_substeps = 5;
  // Signal stops (the nominal law): a stop line more than signal_passed_margin
  // behind the ego's front has been passed and is not stopped for; within
  // stand_distance of its stop point the ego stands (brakes to 0 in one
  // control step, at most emergency_decel); farther away it brakes at the
  // constant v^2 / 2d once that reaches signal_brake_fraction x comfort_decel
  // (before that, braking would only creep up to the line).
  double signal_passed_margin = 0.5;  // m
  double stand_distance = 0.2;        // m
  double signal_brake_fraction = 0.5; // of comfort_decel
  void validate(const std::string& where) const;
};

struct ClosedLoopConfig {
  PlannerConfig planner;
  double tick = 0.5;               // s between predictions and plans (the samples' dt)
  double control_step = 0.1;       // s between speed commands (a whole number of SUMO steps)
  double hard_brake_threshold = -4.0;  // m/s^2: an ego step below it is hard braking
  WarningConfig warnings;          // footprints, warn_ttc, radius of the pairs and the predicted agents
  bool ssm = true;                 // SUMO's SSM device on the egos (min TTC, max DRAC, PET)
  double ssm_range = 50.0;         // m, the device's detection range
  // Scenarios (by name) whose SSM device measures TTC and DRAC but not PET,
  // and scenarios without the device: SUMO 1.15's SSM device aborts on an
  // internal assertion (MSDevice_SSM::updatePassedEncounter) on some
  // crossing encounters at junctions (docs/closed_loop.md "SSM and SUMO 1.15").
  std::vector<std::string> ssm_without_pet = {};
  std::vector<std::string> ssm_off = {"conflict_urban_red_light", "stress_red_light_runner", "stress_turn_across",
                                       "stress_pull_out"};
  double collision_mingap_factor = 0.0;  // SUMO --collision.mingap-factor: 0 = only real contact
  void validate(const std::string& where) const;
};

// "" = the defaults. Unknown keys are InputErrors naming file:line and key path.
ClosedLoopConfig load_closed_loop_config(const std::string& path);
ClosedLoopConfig closed_loop_config_from_yaml(const std::string& text, const std::string& name);
nlohmann::ordered_json closed_loop_config_to_json(const ClosedLoopConfig& c);

}  // namespace trajfuse::sim
