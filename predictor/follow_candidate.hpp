#pragma once
// The follow candidate (extended variant, docs/fusion.md "The follow
// candidate"): the agent's speed over the horizon as the Intelligent Driver
// Model (Treiber, Hennecke & Helbing 2000) gives it behind its leader, along
// the EKF heading. Why: most braking has not begun in the history (the
// diagnosis), so no history-only candidate can call it; what anticipates it is
// the car ahead. The five EKF modes brake at a fixed rate or not at all; this
// candidate brakes as the gap and closing speed ask, and starts as the leader
// pulls away. Without a leader the feature builder uses the CV candidate
// C_1 itself (bit for bit), so this function always has a leader.
#include "predictor/types.hpp"
#include "predictor/unicycle_model.hpp"

namespace trajfuse {

struct FollowCandidateConfig {
  bool enabled = false;
  double accel = 1.5;             // m/s^2, IDM maximum acceleration a
  double decel = 2.0;             // m/s^2, IDM comfortable deceleration b
  double time_headway = 1.2;      // s, IDM desired time gap T
  double min_gap = 2.0;           // m, IDM jam distance s0
  double max_decel = 9.0;         // m/s^2, the IDM's deceleration is clipped to this
  double min_desired_speed = 1.0; // m/s, floor of the desired speed v0 = max(v, v_lead, this)
  int substeps = 5;               // Euler steps per sample period dt
};

// The leader as the follow candidate needs it (from the leader search of
// features.hpp): bumper-to-bumper gap and speed along our heading.
struct FollowLeader {
  double gap = 0.0;    // m
  double speed = 0.0;  // m/s along the agent's heading (negative: oncoming)
};

// Writes `horizon` points into `out`, one per dt: from the EKF's x_hat
// (x, y, theta, v), the agent moves along theta by the distance the IDM
// integrates (explicit Euler on speed, trapezoid on distance, `substeps` per
// dt), behind a leader that keeps its speed (floored at 0).
void follow_candidate(const FollowCandidateConfig& config, const UnicycleModel::State& state,
                      const FollowLeader& leader, double dt, int horizon, Trajectory& out);

}  // namespace trajfuse
