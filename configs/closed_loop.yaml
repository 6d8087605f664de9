# Closed-loop runs (trajfuse closed-loop; closedloop/closed_loop_config.hpp holds the
# same defaults and a test checks that this file states exactly them).
planner:
  desired_speed: 0.0        # m/s; 0 = the speed limit of the ego's current lane
  speed_gain: 1.0           # 1/s, speed tracking a = gain x (desired - v)
  max_accel: 2.0            # m/s^2
  comfort_decel: 3.0        # m/s^2, speed tracking and signal stops
  emergency_decel: 8.0      # m/s^2, the hardest braking on a warning
  accel_set: [1.0, 0.0, -1.0, -2.0, -3.0, -4.0, -6.0]   # m/s^2 tried below the nominal one; -emergency_decel last
  horizon: 6                # ticks planned and checked (3 s)
  stop_margin: 1.0          # m short of a stop line
  lookahead_path: 150.0     # m of route lanes ahead the plan may use
  check_substeps: 5         # plan checks per tick, interpolated (warnings use the ticks, method.md 10)
  signal_passed_margin: 0.5 # m: a stop line this far behind the front is passed, not stopped for
  stand_distance: 0.2       # m from the stop point within which the ego stands (stops in one control step)
  signal_brake_fraction: 0.5  # x comfort_decel: a signal stop brakes once v^2/2d reaches this
tick: 0.5                   # s between predictions and plans
control_step: 0.1           # s between speed commands
hard_brake_threshold: -4.0  # m/s^2
warnings:
  footprint_margin: 0.3     # m on every side
  warn_ttc: 3.0             # s
  radius: 50.0              # m: vehicles this close to an ego are predicted and scored
  ego_length: 4.084         # m, used only when SUMO gives no size
  ego_width: 1.73
  min_heading_step: 0.1     # m
  other_length: 4.5         # m, used only when SUMO gives no size
  other_width: 1.8
  lead_time_bin: 0.0        # s; 0 = the tick
sumo:
  ssm: true                 # SSM device on the egos: min TTC, max DRAC, PET
  ssm_range: 50.0           # m
  # Scenarios (by name) whose SSM device drops PET, and scenarios without the
  # device: SUMO 1.15's SSM aborts (MSDevice_SSM::updatePassedEncounter) on
  # some junction crossings (docs/closed_loop.md "SSM and SUMO 1.15").
  ssm_without_pet: []
  ssm_off: [conflict_urban_red_light, stress_red_light_runner, stress_turn_across, stress_pull_out]
  collision_mingap_factor: 0.0   # only real contact is a collision
