# Stress family ramp_merge (docs/stress.md, docs/scenarios.md): on the
# on-ramp merge family in sparse traffic (100 veh/h), a car comes up the ramp
# accelerating at merge_accel, reaches the acceleration lane 2 s before the
# ego (at 10 m/s, 60 m or so ahead of it), keeps accelerating and changes into
# the ego's lane once the faster ego has closed to 20 m. Its acceleration is
# in its 4 s history before it enters the ego's lane. The difficulty key is
# stressors.ego_events.0.merge_accel (0.5 m/s^2 here, the hardest level):
# the gentler the merger accelerates, the faster the ego closes on it.
name: stress_ramp_merge
family: onramp_merge
description: "sparse traffic on the merge; a car from the on-ramp accelerating at 0.5 m/s^2 changes into the ego's lane 20 m ahead of it"
duration: 25
warmup: 20
road: {lanes: 1, upstream_length: 350.0}
traffic: {demand: 100}
stressors:
  drivers: {sigma: 0.0}
  assertive_lane_changes: {share: 0.0}
  hard_braking: {rate: 0.0}
  acceleration_bursts: {rate: 0.0}
  cut_ins: {rate: 0.0}
  ego_events:
    - {kind: ramp_merge, at: 0.0, route: ["ramp", "merge", "downstream"], trigger_distance: 150.0, arrival_offset: -4.0,
       merge_speed: 10.0, merge_accel: 0.5, gap: 20.0, lane_change_duration: 2.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
