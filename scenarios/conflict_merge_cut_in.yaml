# Closed-loop conflict on the on-ramp merge family: a car squeezes in ahead of
# the ego from the neighbouring lane, 2 m ahead and 6 m/s slower, and half a
# second into the lane change brakes at 9 m/s^2 for 3 s (docs/closed_loop.md).
name: conflict_merge_cut_in
family: onramp_merge
description: "a car squeezes in ahead of the ego near the merge and brakes"
duration: 40
warmup: 20
traffic: {demand: 900}
stressors:
  drivers: {sigma: 0.0}
  assertive_lane_changes: {share: 0.0}
  hard_braking: {rate: 0.0}
  acceleration_bursts: {rate: 0.0}
  cut_ins: {rate: 0.0}
  ego_events:
    - {kind: cut_in, at: 4.0, side: right, behind: 15.0, speed_delta: 4.0, gap: 2.0,
       lane_change_duration: 3.0, cut_speed_delta: -6.0, brake_decel: 9.0, brake_delay: 0.5, brake_duration: 3.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
