# `trajfuse stress` (docs/stress.md): difficulty-graded conflict families in
# closed loop. Every family is a scenario file and one difficulty key (a
# scenario key path, as `closed-loop --set key=value`), its admissible range
# and its levels from easy to hard; every family x level x seed x variant is
# one ordinary `trajfuse closed-loop` run of `duration` s.
format: trajfuse.stress-config/1
name: stress
seeds: "1..20"
variants: [none, cv, ekf_mean, baseline, fused, oracle]
duration: 25                 # s recorded per run; every conflict is over by then
oracle_iterations: 4         # the oracle's fixed point (docs/closed_loop.md); 4 reach it on these scenes
# baseline and fused are trained by the command on the families' own traffic
# (their scenarios at the default keys), seeds disjoint from the stress seeds.
training:
  seeds: [1001, 1002]
  heldout_seeds: [1003]
  duration: 60
# checkpoints: {baseline: context_net.json, fusion: fusion.json}   # instead of training
families:
  lead_brake:
    scenario: ../scenarios/stress_lead_brake.yaml
    description: "In sparse traffic a car cuts in 12 m ahead of the ego at its speed and brakes for 5 s."
    parameter: stressors.ego_events.0.brake_decel
    label: "lead braking deceleration (m/s^2)"
    range: [0, 9]
    levels: [2, 3, 4.5, 6, 7.5, 9]
    quick_levels: [2, 4.5, 9]
  cut_in_gap:
    scenario: ../scenarios/stress_cut_in_gap.yaml
    description: "In sparse traffic a car cuts in ahead of the ego and brakes to 8 m/s slower; the gap it cuts in at shrinks."
    parameter: stressors.ego_events.0.gap
    label: "cut-in gap (m)"
    range: [0, 40]
    levels: [20, 14, 10, 7, 4, 2]
    quick_levels: [20, 10, 4]
  merge_squeeze:
    scenario: ../scenarios/stress_merge_squeeze.yaml
    description: "In sparse traffic on the merge, a car squeezes in 2 m ahead, slowing to 2 m/s below the ego's speed, and brakes ever harder."
    parameter: stressors.ego_events.0.brake_decel
    label: "squeezing car's braking after the lane change (m/s^2)"
    range: [0, 9]
    levels: [2, 4, 5, 6, 7.5, 9]
    quick_levels: [2, 5, 9]
  lead_two_stage_brake:
    scenario: ../scenarios/stress_lead_two_stage_brake.yaml
    description: "In sparse traffic a leader cuts in 12 m ahead, brakes gently (1.5 m/s^2 for 3 s), then harder: the regime shows in its history."
    parameter: stressors.ego_events.0.brake_decel
    label: "second-stage deceleration (m/s^2)"
    range: [0, 9]
    levels: [1.5, 3, 4.5, 6, 7.5, 9]
    quick_levels: [1.5, 4.5, 9]
  pull_out:
    scenario: ../scenarios/stress_pull_out.yaml
    description: "In a sparse 50 km/h grid a car standing at its red stop line pulls out across the ego's path from standstill, timed to reach it with the ego; the harder it pulls away, the later it starts and the less of its motion is in its history."
    parameter: stressors.ego_events.0.pull_accel
    label: "pull-out acceleration from standstill (m/s^2)"
    range: [0.1, 6]
    levels: [1, 1.5, 2, 2.5, 3, 6]
    quick_levels: [1, 2, 6]
  turn_across:
    scenario: ../scenarios/stress_turn_across.yaml
    description: "In a sparse 50 km/h grid an oncoming car slows to 3.5 m/s and turns left across the ego's lane; the later it enters the junction, the closer the ego is when it crosses."
    parameter: stressors.ego_events.0.arrival_offset
    label: "turner's junction entry after the ego's (s)"
    range: [-6, 0]
    levels: [-4, -3, -2.5, -2, -1.5, -1]
    quick_levels: [-4, -2, -1]
  ramp_merge:
    scenario: ../scenarios/stress_ramp_merge.yaml
    description: "A slow car from the on-ramp (6 m/s) drifts into the ego's lane over 5 s, its lateral speed building up for 2.5 s; the smaller the gap at which it crosses the lane line, the less of its drift is in its history when the ego must brake."
    parameter: stressors.ego_events.0.gap
    label: "gap ahead of the ego when the merger crosses the lane line (m)"
    range: [0, 40]
    levels: [10, 6, 4.5, 3, 1.5, 0]
    quick_levels: [10, 4.5, 0]
quick:                       # --quick: a first look in under 2 minutes
  seeds: [1, 2]
  variants: [cv, ekf_mean, fused, oracle]
  families: [lead_brake, cut_in_gap]
  training: {seeds: [1001], heldout_seeds: [1003], duration: 20, baseline_epochs: 3, fusion_epochs: 3}
bootstrap: {resamples: 1000, seed: 20, confidence: 0.95}
job:
  timeout: 300               # s per run (the oracle's iterations included)
  retries: 1
slurm:
  shards: 4
  cpus_per_task: 2
  mem: 2G
  time: "01:00:00"
  merge_mem: 1G
  merge_time: "00:15:00"
