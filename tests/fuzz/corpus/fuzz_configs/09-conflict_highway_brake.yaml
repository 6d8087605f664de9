	# Closed-loop conflict: a car overtakes the ego, cuts in 3 m ahead of it and
# brakes as hard as it can (9 m/s^2): the lead hard-braking of issue #7.
# A leader that was already in the ego's lane cannot make an ego that trusts
# `none` crash (it keeps its 3 s plan clear of where everyone stands now),
# so the braking leader arrives by a cut-in (docs/scenarios.md).
name: conflict_highway_brake
family: highway
description: "lead vehicle cuts in 3 m ahead of the ego and brakes at 9 m/s^2"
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
    - {kind: cut_in, at: 6.0, side: left, behind: 15.0, speed_delta: 4.0, gap: 3.0,
       lane_change_duration: 3.0, cut_speed_delta: 0.0, brake_decel: 9.0, brake_delay: 1.0, brake_duration: 5.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
