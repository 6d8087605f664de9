
# The CI regression gate (trajfuse regress, docs/run.md): a small fixed study
# that retrains the built-in baseline and the fusion model on its own seeds,
# then scores ADE/FDE per regime, open-loop warning F1 and closed-loop
# collisions, compared with results/reference/regression.json.
# Update the reference deliberately: trajfuse regress --update-reference.
format: trajfuse.regression-suite/1
name: trajfuse.regress
study:
  families: [highway, urban_grid, onramp_merge, conflict_highway_cut_in]
  scenarios_dir: ../scenarios
  seeds: {train: [11], heldout: [12], eval: [13]}
  duration: 40
  jobs: 2
  job_timeout: 600
  baseline: {config: context_net.yaml, epochs: 4}
  fusion: {config: fusion.yaml, epochs: 15}
  evaluation: {config: eval.yaml}
  closed_loop:
    enabled: true
    scenarios: [conflict_highway_brake, conflict_merge_cut_in]
    seeds: {from: 1, to: 4}
    predictors: [none, cv, baseline, fused]
    config: closed_loop.yaml
gate:   # first matching rule wins; a metric is REGRESSED past max(absolute, relative x |reference|)
  - {metric: "ade.*", better: lower, relative: 0.03, absolute: 0.005}
  - {metric: "fde.*", better: lower, relative: 0.03, absolute: 0.01}
  - {metric: "improvement.*", better: higher, absolute: 0.02}
  - {metric: "warnings.*.f1", better: higher, absolute: 0.03}
  - {metric: "warnings.*.recall", better: higher, absolute: 0.05}
  - {metric: "warnings.*.false_warnings_per_hour", better: lower, relative: 0.1, absolute: 5}
  - {metric: "closed_loop.*.warning_f1", better: higher, absolute: 0.03}
  - {metric: "closed_loop.*.collisions", better: lower, absolute: 0}
  - {metric: "closed_loop.*.hard_brakes", better: lower, absolute: 1}
