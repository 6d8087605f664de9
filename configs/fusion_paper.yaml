# The paper's fusion (docs/method.md sections 6-8, checkpoint format 1): configs/fusion.yaml
# with `variant: paper`, a row of the ablation table (configs/run_ablation.yaml,
# docs/fusion.md). Every key is optional; an unknown key is an error.
variant: paper
features:
  frame: heading       # heading: origin q_now, +x along the EKF heading; translate: world axes
  std_floor: 1.0e-6    # floor on each feature's training standard deviation
network:
  hidden: [128, 128]   # MLP 99 -> 128 -> 128 -> 6, ReLU between layers
objective:
  smooth_l1_beta: 1.0  # m, SmoothL1 is quadratic below beta
  l_ce: 0.1            # cross-entropy against the oracle label k*
  l_base: 0.05         # baseline retention, mean(1 - w_0)
  l_guard: 1.0         # guard, mean(max(0, f - b - guard_margin))
  guard_margin: 0.05
training:
  epochs: 40
  batch_size: 512
  seed: 0              # initialisation and shuffling
  threads: 2           # gradient shards per mini-batch (result depends on it, not on timing)
  adam:
    learning_rate: 1.0e-3
    beta1: 0.9
    beta2: 0.999
    eps: 1.0e-8
