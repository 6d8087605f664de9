# Stress family lead_two_stage_brake (docs/stress.md): a leader that starts
# braking gently, as before a queue, and then brakes harder. A car overtakes
# the ego 6 m/s faster, cuts in 12 m ahead at the ego's speed and, 3.5 s into
# the lane change (it is in the lane by then), brakes at 1.5 m/s^2 for 3 s
# (the regime shows in its 4 s history) and then at brake_decel for 4 s. The
# difficulty key is the second stage's deceleration,
# stressors.ego_events.0.brake_decel. The conflict of
# conflict_lead_two_stage_brake.yaml in sparse traffic (100 veh/h), 2 s after
# the ego departs, so that the cut-in happens on every seed (docs/stress.md
# "Why the curves were flat").
name: stress_lead_two_stage_brake
family: highway
description: "sparse traffic; a leader 12 m ahead brakes at 1.5 m/s^2 for 3 s, then at 8 m/s^2"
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
       lane_change_duration: 3.0, cut_speed_delta: 0.0, brake_decel: 8.0, brake_delay: 3.5, brake_duration: 4.0,
       pre_brake_decel: 1.5, pre_brake_duration: 3.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
