# The former stress family pull_out, kept as a control of its lane-change form (tests/closedloop/test_stress_events.cpp): on a two-lane
# street (50 km/h) in sparse traffic, a car stands in the lane beside the ego
# 40 m ahead of it, pulls away at pull_accel as the ego comes and, once the
# faster ego has closed to 15 m, changes into the ego's lane, still
# accelerating. The standstill and the acceleration are in its 4 s history
# before it enters the ego's lane. The difficulty key is
# stressors.ego_events.0.pull_accel (0.25 m/s^2 here, the hardest level): the
# gentler the pull-away, the slower the car that enters the ego's lane.
name: stress_pull_out_lane_change
family: highway
description: "sparse two-lane street; a car pulls away from standstill at 0.25 m/s^2 and changes into the ego's lane 15 m ahead of it"
duration: 25
warmup: 20
road: {length: 1500, lanes: 2, speed_limit: 13.89}
traffic: {demand: 100}
stressors:
  drivers: {sigma: 0.0}
  assertive_lane_changes: {share: 0.0}
  hard_braking: {rate: 0.0}
  acceleration_bursts: {rate: 0.0}
  cut_ins: {rate: 0.0}
  ego_events:
    - {kind: pull_out, at: 3.0, side: right, ahead: 40.0, pull_accel: 0.25, gap: 15.0, lane_change_duration: 2.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
