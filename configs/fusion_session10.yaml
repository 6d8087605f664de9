# Ablation row `session10` (docs/fusion.md "The sharp-turn candidates"): the
# default of session 10, fitted on the training split alone (the paper's
# protocol), SmoothL1 beta 1 m, regime balance 0.25, no baseline modes
# (checkpoint format 4). Every key is optional; an unknown key is an error.
variant: extended
extended:
  standstill_gate:     # a car standing in its last `steps` steps gets exactly C_0
    enabled: true
    speed: 0.5         # m/s, each step shorter than speed * dt
    steps: 1
  leader:              # nearest car ahead in the lane, from the sample's neighbours
    enabled: true
    range: 50.0        # m
    lane_half_width: 1.8
    max_heading_difference: 0.785
    min_gap: 0.5       # m, floor of the gap in the required deceleration
    max_required_decel: 10.0
  map:                 # own lane from the sample's map: does it end ahead, where, how it bends
    enabled: true
    range: 50.0        # m, how far ahead the samples' map reaches
    lane_half_width: 1.8
    max_heading_difference: 0.785
    end_margin: 2.0
    lookahead: 20.0    # m
  follow:              # a seventh candidate: the IDM's speed behind the leader (docs/fusion.md
    enabled: true      # "The follow candidate"; checkpoint format 3)
    accel: 1.5         # m/s^2, IDM maximum acceleration a
    decel: 2.0         # m/s^2, IDM comfortable deceleration b
    time_headway: 1.2  # s, IDM desired time gap T
    min_gap: 2.0       # m, IDM jam distance s0
    max_decel: 9.0     # m/s^2, clip of the IDM's deceleration
    min_desired_speed: 1.0  # m/s, floor of v0 = max(v, v_lead, this)
    substeps: 5        # Euler steps per 0.5 s
  sharp_turns:         # two more candidates: the unicycle turning at least yaw_rate each way
    enabled: true      # (docs/fusion.md "The sharp-turn candidates"; checkpoint format 4)
    yaw_rate: 0.35     # rad/s, floor of |omega| (the paper's Left/Right: 0.18)
    accel: 0.0         # m/s^2 through the turn
  objective:           # the extended variant's own guard weight (training only)
    l_guard: 0.25
  regime_balance: 0.25 # sample weights (N / (R n_r))^balance by regime; 0: none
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
