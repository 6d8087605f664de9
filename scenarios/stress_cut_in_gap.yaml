# Stress family cut_in_gap (docs/stress.md): a car overtakes the ego 6 m/s
# faster, cuts in `gap` m ahead of it (2 m here, the hardest level) and, half
# a second into the lane change, brakes at 9 m/s^2 to 8 m/s below the ego's
# speed. The difficulty key is stressors.ego_events.0.gap. The conflict of
# conflict_highway_cut_in.yaml (kept unchanged as a foresight control) in
# sparse traffic (100 veh/h) and starting 2 s after the ego departs, so that
# the cut-in happens on every seed (docs/stress.md "Why the curves were flat").
name: stress_cut_in_gap
family: highway
description: "sparse traffic; a car cuts in 2 m ahead of the ego and brakes at 9 m/s^2 to 8 m/s slower"
duration: 25
warmup: 20
road: {length: 2500, lanes: 3, speed_limit: 30.0}
traffic: {demand: 100}
stressors:
  drivers: {sigma: 0.0}
  assertive_lane_changes: {share: 0.0}
  hard_braking: {rate: 0.0}
  acceleration_bursts: {rate: 0.0}
  cut_ins: {rate: 0.0}
  ego_events:
    - {kind: cut_in, at: 2.0, side: left, behind: 10.0, speed_delta: 6.0, gap: 2.0,
       lane_change_duration: 3.0, cut_speed_delta: -8.0, brake_decel: 9.0, brake_delay: 0.5, brake_duration: 2.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
