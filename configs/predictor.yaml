# EKF multi-mode candidate generator (docs/method.md sections 1-5).
# Units: metres, seconds, radians. Every key is optional; an unknown key is an error.
sample:
  dt: 0.5          # s between history points (2 Hz)
  history: 8       # H, history points q_0..q_7 (q_7 is now)
  horizon: 6       # T, predicted points
observations:
  min_heading_step: 0.10   # m; shorter steps leave the heading undefined (forward-filled)
  v_max: 40.0              # m/s, speed clip
  a_min: -8.0              # m/s^2, acceleration clip
  a_max: 4.0
  omega_max: 1.0           # rad/s, yaw-rate clip (symmetric)
ekf:
  p0: [10.0, 10.0, 3.141592653589793, 5.0]   # initial covariance diagonal [px, py, theta, v]
  q: [0.25, 0.25, 0.0225, 1.0]                # process noise diagonal
  r: [1.0, 1.0, 0.0625, 2.25]                 # observation noise diagonal
modes:
  control_window: 3        # representative controls average the last 3 a_i / omega_i
  accel_min: 1.5           # Accel mode: a = max(a_rep, accel_min)
  decel_max: -2.0          # Decel mode: a = min(a_rep, decel_max)
  left_min: 0.18           # Left mode: omega = max(omega_rep, left_min)
  right_max: -0.18         # Right mode: omega = min(omega_rep, right_max)
scores:
  a_thr: 0.5
  omega_thr: 0.05
  cv:            # CV = bias - |a_rep|/a_scale - |omega_rep|/omega_scale
    bias: 1.2
    a_scale: 1.0
    omega_scale: 0.12
  longitudinal:  # Accel/Decel = (+-a_rep - a_thr)/a_scale - |omega_rep|/omega_scale
    a_scale: 0.9
    omega_scale: 0.18
  turning:       # Left/Right = (+-omega_rep - omega_thr)/omega_scale - |a_rep|/a_scale
    omega_scale: 0.08
    a_scale: 3.0
