# trajfuse run --config configs/run_transfer.yaml: the default study plus the
# paper's Table 2 (docs/run.md "Transfer across predictors"): the fusion applied
# to several frozen predictors, 3 fusion training seeds each. A separate config
# because it adds about 15 minutes to the default run (which `make demo` runs);
# the closed loop is off here, it is the default run's. Every key is optional;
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
transfer:                       # paper Table 2; entries with the same predictor share training
  seeds: [0, 1, 2]              # fusion training seeds (training.seed of fusion.yaml)
  predictors:
    - {name: context_net, predictor: context_net}            # the run's own baseline, top-1
    - {name: context_net_k5, predictor: context_net, top_k: 5, mode_policy: diverse}   # the same, K modes: minADE_5 / minFDE_5
      # mode_policy: all (every mode fused) or diverse (docs/fusion.md "Mode policies"; beats minADE_5 on every seed)
    - {name: context_net_no_map_neighbors, predictor: context_net, config: context_net_no_map_neighbors.yaml}
    # - {name: mine, predictor: file, path: mine_train_heldout.jsonl, eval_path: mine_eval.jsonl}
    # - {name: ext, predictor: external, command: "python3 my_predictor.py"}
quick:                          # trajfuse run --quick: a first look in about a minute
  duration: 20
  baseline_epochs: 2
  fusion_epochs: 5
  closed_loop_seeds: 2
