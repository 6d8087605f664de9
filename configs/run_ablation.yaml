# trajfuse run --config configs/run_ablation.yaml: the default study plus the
# ablation table of issue 16 item 6 (docs/run.md "Ablation table"): fusion
# variants trained like the run's fusion step, every variant x regime on the
# evaluation seeds and on the noisy families' evaluation seeds, with bootstrap
# intervals. A separate config because it adds 3 fusion trainings and 10
# fuse + evaluate steps to the default run (measured in docs/run.md); the
# closed loop is off here, it is the default run's. Every key is optional;
# an unknown key is an error. Paths are relative to this file's folder.
format: trajfuse.run-config/1
families: [highway, stop_and_go, onramp_merge, urban_grid, curves, roundabout]
scenarios_dir: ../scenarios     # <dir>/<family>.yaml
seeds:                          # disjoint: the paper's protocol
  train: [1]                    # the baseline and the fusion model learn from these
  heldout: [2]                  # baseline epoch and fusion checkpoint chosen here
  eval: [3]                     # reported, never used for a choice
duration: 90                    # s recorded per simulation, after the scenario's warm-up
jobs: 2                         # simulations and closed-loop runs at once
job_timeout: 1800               # s per simulation or closed-loop run
baseline:
  config: context_net.yaml
  epochs: 0                     # 0: the baseline config's own
fusion:
  config: fusion.yaml
  epochs: 0                     # 0: the fusion config's own
evaluation:
  config: eval.yaml
closed_loop:
  enabled: false                # the default run (configs/run.yaml) has it
  scenarios: [conflict_highway_brake, conflict_highway_cut_in, conflict_merge_cut_in, conflict_urban_red_light]
  seeds: {from: 1, to: 20}      # the same seeds for every variant (paired; issue #7 asks for 20)
  predictors: [none, cv, ekf_mean, baseline, fused, oracle]   # oracle: the upper bound
  config: closed_loop.yaml
ablation:                       # rows of the table; each trained like the run's fusion step
  variants:
    - {name: paper, config: fusion_paper.yaml}           # docs/method.md exactly
    - {name: gate, config: fusion_gate.yaml}             # standstill gate alone (2 steps)
    - {name: g1_leader, config: fusion_g1_leader.yaml}   # gate (1 step) + leader: the default without map
    - {name: session10, config: fusion_session10.yaml}   # sharp turns, balance 0.25, fitted on the training split
    - {name: no_modes, config: fusion_no_modes.yaml}     # the default without the baseline's other modes
    - {name: extended, config: fusion.yaml}              # the default: the run's own fusion step, reused
  noisy_families: [highway_noisy, urban_grid_noisy]      # evaluation seeds only, 0.2 m history noise
quick:                          # trajfuse run --quick: a first look; the ablation runs with these sizes too
  duration: 20
  baseline_epochs: 2
  fusion_epochs: 5
  closed_loop_seeds: 2
