	# Multi-lane motorway in free flow, with injected hard braking, acceleration
# bursts and cut-ins (docs/scenarios.md). Every key is listed with its value;
# these are the built-in defaults of the family (scenario/scenario.cpp).
name: highway
family: highway
description: "multi-lane motorway, free flow with injected hard braking and acceleration bursts"
duration: 300            # s recorded
warmup: 60               # s simulated before recording starts

road:
  length: 3000           # m
  lanes: 3
  speed_limit: 33.33     # m/s (120 km/h)

traffic:
  demand: 4500           # vehicles per hour entering
  truck_share: 0.1
  speed_dev: 0.1         # spread of desired speeds (SUMO speedDev)
  car:   {length: 4.5, width: 1.8, accel: 2.6, decel: 4.5, emergency_decel: 9.0, max_speed: 50.0, min_gap: 2.5}
  truck: {length: 12.0, width: 2.5, accel: 1.3, decel: 4.0, emergency_decel: 7.0, max_speed: 25.0, min_gap: 3.0}

stressors:
  drivers: {sigma: 0.5, tau: 1.0}     # Krauss imperfection, reaction time (s)
  assertive_lane_changes:
    share: 0.2                        # of cars
    lc_assertive: 3.0
    lc_speed_gain: 3.0
    lc_cooperative: 0.2
    lc_impatience: 0.8
    min_gap: 1.0
  hard_braking:
    rate: 20.0                        # events per vehicle-hour
    vehicle_share: 1.0
    decel: [4.0, 8.0]                 # m/s^2, uniform
    duration: [1.0, 3.0]              # s, uniform
    min_speed: 8.0                    # m/s
  acceleration_bursts:
    rate: 10.0
    vehicle_share: 1.0
    accel: [2.0, 3.5]
    duration: [2.0, 4.0]
    min_gap_ahead: 40.0               # m
  cut_ins:
    rate: 10.0
    vehicle_share: 1.0
    gap_behind: [3.0, 20.0]           # m to the vehicle cut off
    min_speed: 5.0
    duration: 3.0                     # s
  right_of_way_violations:
    rate: 0.0
    vehicle_share: 1.0
    approach_distance: 30.0
    duration: 8.0

perception:
  position_sigma: 0.0    # m
  drop_probability: 0.0
  latency: 0.0           # s

collisions:
  action: warn
  check_junctions: true
  time_to_teleport: 300.0

ego: null
