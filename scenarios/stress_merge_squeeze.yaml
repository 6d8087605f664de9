# Stress family merge_squeeze (docs/stress.md): on the on-ramp merge family in
# sparse traffic (100 veh/h), a car overtakes the ego 6 m/s faster from the
# neighbouring lane and squeezes into the ego's lane 2 m ahead of it, slowing
# to 2 m/s below the ego's speed during the lane change (at its type's 4.5
# m/s^2: the deceleration is in its history), and 1 s into the lane change
# brakes at brake_decel for 2 s. The difficulty key is
# stressors.ego_events.0.brake_decel (9 m/s^2 here, the hardest level).
# conflict_merge_cut_in.yaml (900 veh/h, 6 m/s slower, 9 m/s^2 for 3 s half a
# second into the change) is kept unchanged as a foresight control.
name: stress_merge_squeeze
family: onramp_merge
description: "sparse traffic on the merge; a car squeezes in 2 m ahead of the ego, 2 m/s slower, and brakes at 9 m/s^2"
duration: 25
warmup: 20
traffic: {demand: 100}
stressors:
  drivers: {sigma: 0.0}
  assertive_lane_changes: {share: 0.0}
  hard_braking: {rate: 0.0}
  acceleration_bursts: {rate: 0.0}
  cut_ins: {rate: 0.0}
  ego_events:
    - {kind: cut_in, at: 2.0, side: right, behind: 10.0, speed_delta: 6.0, gap: 2.0,
       lane_change_duration: 3.0, cut_speed_delta: -2.0, brake_decel: 9.0, brake_delay: 1.0, brake_duration: 2.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
