# Stress family pull_out (docs/stress.md, docs/scenarios.md): in a sparse
# urban grid (50 km/h, 60 veh/h) a car stands at the red stop line of the
# side street crossing the ego's at r1c1 and pulls out across the ego's path
# from standstill at pull_accel, timed so that its front reaches the ego's
# path 0.15 s after the ego's front would (arrival_offset 0.15), ignoring its
# red light and the right of way it owes the ego. It is added once the ego
# is 100 m from the junction, so its standstill and then its accelerating
# approach are in its 4 s history before the conflict. The difficulty key is
# stressors.ego_events.0.pull_accel (6 m/s^2 here, the hardest level): the
# harder it pulls away, the later it starts and the shorter its motion is in
# its history when the ego must decide. speed_dev 0: every car (the ego too)
# drives at the limit, since the ego's own spread of desired speeds (13-15
# m/s with the default 0.1) decided more than the difficulty key did.
name: stress_pull_out
family: urban_grid
description: "sparse 50 km/h grid; a car standing at its red light pulls out across the ego's path at r1c1 at 6 m/s^2"
duration: 25
warmup: 20
traffic: {demand: 60, speed_dev: 0.0}
stressors:
  drivers: {sigma: 0.0}
  assertive_lane_changes: {share: 0.0}
  hard_braking: {rate: 0.0}
  acceleration_bursts: {rate: 0.0}
  cut_ins: {rate: 0.0}
  right_of_way_violations: {rate: 0.0}
  ego_events:
    - {kind: pull_out, at: 0.0, route: ["r0c1-r1c1", "r1c1-r2c1"], trigger_distance: 100.0, pull_accel: 6.0, arrival_offset: 0.15}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
