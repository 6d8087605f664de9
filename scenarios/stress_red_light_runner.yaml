# Stress family red_light_runner (docs/stress.md): the conflict of
# conflict_urban_red_light.yaml (kept unchanged as a foresight control) in
# sparse traffic (60 veh/h) without random right-of-way violations or hard
# braking, on 72 km/h streets, the runner added once the ego is 60 m from the
# end of its lane (so that it is seen for 4 s before the conflict). The
# difficulty key is stressors.ego_events.0.runner_accel (6 m/s^2 here, the
# hardest level): the runner reaches its stop line with the ego and at the
# street's speed, but accelerating at that rate from a lower speed (from
# standstill at 6), so constant velocity underestimates where it will be.
name: stress_red_light_runner
family: urban_grid
description: "sparse 72 km/h grid; a car accelerating at 6 m/s^2 runs its red light across the ego's path at r1c1"
duration: 40
warmup: 20
road: {speed_limit: 20.0}
traffic: {demand: 60}
stressors:
  drivers: {sigma: 0.0}
  assertive_lane_changes: {share: 0.0}
  hard_braking: {rate: 0.0}
  acceleration_bursts: {rate: 0.0}
  cut_ins: {rate: 0.0}
  right_of_way_violations: {rate: 0.0}
  ego_events:
    - {kind: red_light_runner, at: 0.0, route: ["r0c1-r1c1", "r1c1-r2c1"], trigger_distance: 60.0, runner_accel: 6.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
