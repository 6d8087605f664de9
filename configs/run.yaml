# trajfuse run: the whole study on the built-in scenarios (docs/run.md).
# Every key is optional (the built-in defaults equal this file); an unknown key
# is an error. Paths are relative to this file's folder.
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
step_timeout: 7200              # s per later step (training, evaluation, the closed-loop step as a whole)
baseline:
  config: context_net.yaml
  epochs: 0                     # 0: the baseline config's own
fusion:
  config: fusion.yaml
  epochs: 0                     # 0: the fusion config's own
evaluation:
  config: eval.yaml
closed_loop:
  enabled: true
  scenarios: [conflict_highway_brake, conflict_highway_cut_in, conflict_merge_cut_in, conflict_urban_red_light]
  seeds: {from: 1, to: 20}      # the same seeds for every variant (paired; issue #7 asks for 20)
  predictors: [none, cv, ekf_mean, baseline, fused, oracle]   # oracle: the upper bound
  config: closed_loop.yaml
quick:                          # trajfuse run --quick: a first look in about a minute
  duration: 20
  baseline_epochs: 2
  fusion_epochs: 5
  closed_loop_seeds: 2
