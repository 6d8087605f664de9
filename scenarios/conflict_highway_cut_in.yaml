# Closed-loop conflict: a car cuts in 2 m ahead of the ego, 6 m/s slower.
name: conflict_highway_cut_in
family: highway
description: "a slower car cuts in 2 m ahead of the ego"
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
       lane_change_duration: 3.0, cut_speed_delta: -8.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
