# Stress family ramp_merge (docs/stress.md, docs/scenarios.md): on the
# on-ramp merge family in sparse traffic (100 veh/h), a slow car comes up the
# ramp (6 m/s at its end, accelerating at 0.3 m/s^2), reaches the
# acceleration lane about 4 s before the ego and drifts into the ego's lane
# over 5 s, its lateral speed and heading building up for 2.5 s (a constant
# yaw rate) before its centre crosses the lane line; the drift is timed so
# that it crosses when its rear is `gap` m ahead of the ego's front (at the
# ego's speed when the drift was scheduled). The difficulty key is
# stressors.ego_events.0.gap (0 here, the hardest level): the smaller it is,
# the earlier the ego must brake, i.e. the less of the drift is in the
# merger's history when braking still helps. traffic.speed_dev is 0, so that
# the ego drives at the road's limit on every seed.
name: stress_ramp_merge
family: onramp_merge
description: "sparse traffic on the merge; a slow car from the on-ramp drifts into the ego's lane over 5 s, crossing the lane line 0 m ahead of it"
duration: 25
warmup: 20
road: {lanes: 1, upstream_length: 350.0}
traffic: {demand: 100, speed_dev: 0.0}
stressors:
  drivers: {sigma: 0.0}
  assertive_lane_changes: {share: 0.0}
  hard_braking: {rate: 0.0}
  acceleration_bursts: {rate: 0.0}
  cut_ins: {rate: 0.0}
  ego_events:
    - {kind: ramp_merge, at: 0.0, route: ["ramp", "merge", "downstream"], trigger_distance: 150.0, arrival_offset: -4.0,
       merge_speed: 6.0, merge_accel: 0.3, gap: 0.0, lane_change_duration: 5.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
