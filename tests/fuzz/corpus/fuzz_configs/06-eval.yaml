# trajfuse evaluate: metrics, regimes, bootstrap and figures (docs/evaluation.md,
# method.md section 9). Units: metres, seconds, radians. Every key is optional;
# an unknown key is an error.
regime:                    # labels from the truth, method.md section 9 "Per regime"
  stationary_speed: 0.5    # m/s; stationary if both v_now and v_end are below it
  min_heading_step: 0.10   # m; shorter segments carry no heading
  turn_threshold: 0.26     # rad; left/right if |dpsi| >= this (sign decides)
  accel_threshold: 0.5     # m/s^2; accel/decel if (v_end - v_now)/(T dt) >= this / <= -this
metrics:
  top_k: [1, 5]            # minADE_k, minFDE_k, miss rate over the k most probable modes
  miss_threshold: 2.0      # m; nuScenes MissRateTopK_2: every top-k mode's max error > this
consistency:
  baseline_tolerance: 1.0e-6    # m; fused "baseline" vs the baseline file's most probable mode
  weight_sum_tolerance: 1.0e-6  # fusion weights must sum to 1 within this
bootstrap:                 # 95 % interval of the relative improvement fused vs baseline
  resamples: 1000
  seed: 0
  confidence: 0.95
report:
  examples_per_regime: 3   # qualitative plots a regime, at improvement quantiles (i+0.5)/n
  cdf_max_points: 400      # points kept a curve in the error CDF figure
warnings:                  # collision warnings, method.md section 10 (docs/evaluation.md "Collision warnings")
  footprint_margin: 0.3    # m added on every side of each footprint rectangle
  warn_ttc: 3.0            # s; a predicted conflict warns when dt x its first step <= this
  radius: 50.0             # m; pairs farther apart (centre to centre now) are not scored
  ego_length: 4.084        # m; ego footprint when a sample gives no "ego_size" (nuScenes ego)
  ego_width: 1.730
  min_heading_step: 0.10   # m; a shorter step is standing still and keeps the previous heading
  other_length: 4.5        # m; footprint of an agent whose size is unknown (0)
  other_width: 1.8
  lead_time_bin: 0.0       # s; lead-time histogram bin width, 0 = the tick spacing dt
