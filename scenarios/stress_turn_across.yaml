# Stress family turn_across (docs/stress.md, docs/scenarios.md): in a sparse
# urban grid (50 km/h, 60 veh/h) a car comes towards the ego on its street,
# slows at 2 m/s^2 to 3.5 m/s and turns left at r1c1 across the ego's lane,
# ignoring the right of way it owes the ego (its green is permissive: the
# conflict of an unsignalised junction). It is added once the ego is 80 m
# from the junction, so its slowing and then its yaw rate building up along
# the turn are in its 4 s history before it is in the ego's lane. The
# difficulty key is stressors.ego_events.0.arrival_offset (s the turner
# enters the junction after the ego reaches its stop line; -1 here, the
# hardest level): the later it turns, the closer the ego is when it crosses.
name: stress_turn_across
family: urban_grid
description: "sparse 50 km/h grid; an oncoming car turns left across the ego's lane at r1c1, entering the junction 1 s before the ego reaches it"
duration: 25
warmup: 20
traffic: {demand: 60}
stressors:
  drivers: {sigma: 0.0}
  assertive_lane_changes: {share: 0.0}
  hard_braking: {rate: 0.0}
  acceleration_bursts: {rate: 0.0}
  cut_ins: {rate: 0.0}
  right_of_way_violations: {rate: 0.0}
  ego_events:
    - {kind: turn_across, at: 0.0, route: ["r1c2-r1c1", "r1c1-r0c1"], trigger_distance: 80.0, turn_speed: 3.5, arrival_offset: -1.0}
collisions: {action: warn, check_junctions: true, time_to_teleport: -1}
ego: {id: ego, depart: 20.0}
