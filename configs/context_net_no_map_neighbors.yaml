# A weaker context_net for the transfer study (paper Table 2, configs/run_transfer.yaml):
# configs/context_net.yaml with the map and the neighbours switched off (use_map,
# use_neighbors, hence also the interaction slots); the target history and the
# ego future remain. Otherwise the built-in neural baseline `context_net`
# (docs/baselines.md). Every key is
# optional; an unknown key is an error.
encoder:
  history: 8             # history points of the target (agent frame)
  horizon: 6             # predicted points
  dt: 0.5                # s
  min_heading_step: 0.10 # m; the agent frame's heading is that of the last step at least this long
  rest_speed: 0.5        # m/s; below this present speed the target's at-rest flag is 1
  max_neighbors: 0       # nearest neighbours encoded (0: the interaction slots below carry them; measured best)
  neighbor_radius: 30.0  # m
  # Interaction slots: leader and follower in the own corridor, nearest ahead-left
  # and ahead-right, among neighbours heading the same way.
  corridor_half_width: 1.6     # m, |lateral offset| of the own corridor
  side_lane_width: 3.2         # m, width of the side corridors beyond it
  interaction_range: 50.0      # m, longitudinal reach
  max_heading_difference: 0.8  # rad
  min_gap: 1.0                 # m, floor of the gap in the closing rate
  max_closing_rate: 2.0        # 1/s, clip of closing speed / gap
  max_lanes: 4           # nearest lane centrelines encoded
  lane_points: 8         # each centreline resampled to this many points
  use_neighbors: false   # ablation switches (false: the block is all zeros)
  use_interactions: true # (use_neighbors: false also zeroes the interaction slots)
  use_map: false
  use_ego: true
network:
  modes: 5               # K trajectories with probabilities
  hidden: [128, 128]
  offset_scale: 1.0      # m per output unit; modes are offsets from constant velocity
  rest_gate: true        # an agent at rest (speed < encoder.rest_speed) gets "stand still" as its most probable mode
  std_floor: 1.0e-6
training:
  smooth_l1_beta: 1.0    # m, winner-takes-all regression loss
  l_cls: 0.5             # weight of the mode-classification cross-entropy
  learning_rate: 1.0e-3  # Adam
  beta1: 0.9
  beta2: 0.999
  eps: 1.0e-8
  epochs: 30
  batch_size: 256
  seed: 0
