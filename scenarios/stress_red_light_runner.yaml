# Stress family red_light_runner (docs/stress.md): the conflict of
# conflict_urban_red_light.yaml (kept unchanged as a foresight control) in
# sparse traffic (60 veh/h) without random right-of-way violations or hard
# braking, so that only the runner meets the ego at r1c1.
name: stress_red_light_runner
family: urban_grid
description: "sparse grid; a car runs its red light across the ego's path at r1c1"
duration: 40
warmup: 20
traffic: {demand: 60}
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
