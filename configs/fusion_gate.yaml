# Ablation row `gate` (docs/fusion.md "Choosing the default"): the standstill gate
# alone, over 2 history steps; leader and map off. Otherwise configs/fusion.yaml.
# Every key is optional; an unknown key is an error.
variant: extended
extended:
  standstill_gate:     # a car standing in its last `steps` steps gets exactly C_0
    enabled: true
    speed: 0.5         # m/s, each step shorter than speed * dt
    steps: 2
  leader:              # nearest car ahead in the lane, from the sample's neighbours
    enabled: false
    range: 50.0        # m
    lane_half_width: 1.8
    max_heading_difference: 0.785
    min_gap: 0.5       # m, floor of the gap in the required deceleration
    max_required_decel: 10.0
  map:                 # own lane from the sample's map: does it end ahead, where, how it bends
    enabled: false
    range: 50.0        # m, how far ahead the samples' map reaches
    lane_half_width: 1.8
    max_heading_difference: 0.785
    end_margin: 2.0
    lookahead: 20.0    # m
  regime_balance: 0.0  # sample weights (N / (R n_r))^balance by regime; 0: none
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
