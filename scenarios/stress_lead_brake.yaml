# Stress family lead_brake (docs/stress.md): a car overtakes the ego 6 m/s
# faster, cuts in 12 m ahead at the ego's speed and, 1 s later, brakes at
# brake_decel for 5 s. The difficulty key is stressors.ego_events.0.brake_decel.
# Unlike the foresight control conflict_highway_brake.yaml (3 m, 900 veh/h,
# unchanged), the traffic is sparse (100 veh/h) and the event starts 2 s after
# the ego departs, so that the cut-in happens on every seed (20 of 20
# measured) and only the braking decides the outcome (docs/stress.md "Why the
# curves were flat").
name: stress_lead_brake
family: highway
description: "sparse traffic; a car cuts in 12 m ahead of the ego and brakes at 9 m/s^2 for 5 s"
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
    - {kind: cut_in, at: 2.0, side: left, behind: 10.0, speed_delta: 6.0, gap: 12.0,
       lane_change_duration: 3.0, cut_speed_delta: 0.0, brake_decel: 9.0, brake_delay: 1.0, brake_duration: 5.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
