# Closed-loop conflict in the signalised grid: while the ego drives through
# junction r1c1 on green, a car from the south runs its red light across the
# ego's path, timed to arrive with it.
name: conflict_urban_red_light
family: urban_grid
description: "a car runs a red light across the ego's path at junction r1c1"
duration: 60
warmup: 20
traffic: {demand: 300}
stressors:
  drivers: {sigma: 0.0}
  assertive_lane_changes: {share: 0.0}
  hard_braking: {rate: 0.0}
  acceleration_bursts: {rate: 0.0}
  cut_ins: {rate: 0.0}
  right_of_way_violations: {rate: 0.0}
  ego_events:
    - {kind: red_light_runner, at: 0.0, route: ["r0c1-r1c1", "r1c1-r2c1"], trigger_distance: 40.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
