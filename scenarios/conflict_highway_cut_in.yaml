# Closed-loop conflict: a car overtakes the ego, cuts in 2 m ahead of it and,
# half a second into the lane change, brakes at 9 m/s^2 to 8 m/s below the
# ego's speed. With a plan check that cannot step over a car (planner
# check_substeps), an ego that trusts `none` brakes for the intruder as soon
# as it overlaps its lane; this intruder brakes too early and too hard for
# that, and for any predictor that only extrapolates the last seconds, while
# foresight (the oracle) brakes before the cut-in (docs/closed_loop.md).
name: conflict_highway_cut_in
family: highway
description: "a car cuts in 2 m ahead of the ego and brakes at 9 m/s^2 to 8 m/s slower"
duration: 40
warmup: 20
road: {length: 2500, lanes: 3, speed_limit: 30.0}
traffic: {demand: 900}
stressors:
  drivers: {sigma: 0.0}
  assertive_lane_changes: {share: 0.0}
  hard_braking: {rate: 0.0}
  acceleration_bursts: {rate: 0.0}
  cut_ins: {rate: 0.0}
  ego_events:
    - {kind: cut_in, at: 6.0, side: left, behind: 15.0, speed_delta: 4.0, gap: 2.0,
       lane_change_duration: 3.0, cut_speed_delta: -8.0, brake_decel: 9.0, brake_delay: 0.5, brake_duration: 2.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
