# The built-in neural baseline `context_net` (docs/baselines.md). Every key is
# optional; an unknown key is an error.
encoder:
  history: 8             # history points of the target (agent frame)
  horizon: 6             # predicted points
  dt: 0.5                # s
  min_heading_step: 0.10 # m; the agent frame's heading is that of the last step at least this long
  max_neighbors: 6       # nearest neighbours encoded
  neighbor_radius: 30.0  # m
  max_lanes: 4           # nearest lane centrelines encoded
  lane_points: 8         # each centreline resampled to this many points
  use_neighbors: true    # ablation switches (false: the block is all zeros)
  use_map: true
  use_ego: true
network:
  modes: 5               # K trajectories with probabilities
  hidden: [128, 128]
  offset_scale: 1.0      # m per output unit; modes are offsets from constant velocity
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
