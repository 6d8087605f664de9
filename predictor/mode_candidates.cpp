#include "predictor/mode_candidates.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "predictor/ekf.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {

namespace {
UnicycleModel::Covariance diagonal(const std::array<double, 4>& d) {
  return Eigen::Vector4d(d[0], d[1], d[2], d[3]).asDiagonal();
}
}  // namespace

CandidateGenerator::CandidateGenerator(const PredictorConfig& config)
    : config_(config),
      model_(config.dt, config.v_max),
      p0_(diagonal(config.p0)),
      q_(diagonal(config.q)),
      r_(diagonal(config.r)) {}

void CandidateGenerator::filter(const Observations& obs, UnicycleModel::State& x,
                                UnicycleModel::Covariance& P) const {
  Ekf<UnicycleModel> ekf(model_, q_, r_);
  ekf.reset(obs.z[0], p0_);
  for (int i = 1; i < obs.count; ++i) {
    ekf.predict(obs.u[i]);
    ekf.update(obs.z[i]);
  }
  x = ekf.state();
  P = ekf.covariance();
}

void CandidateGenerator::rollout(const UnicycleModel::State& x0, const UnicycleModel::Control& u,
                                 Trajectory& traj) const {
  traj.resize(config_.horizon, 2);
  UnicycleModel::State x = x0;
  if (u[UnicycleModel::OMEGA] == 0.0) {
    // Straight modes keep theta fixed (theta + 0 and wrap of an in-range
    // angle are exact), so cos/sin of the heading are computed once; the
    // result equals applying f step by step bit for bit.
    const double c = std::cos(x[UnicycleModel::THETA]), s = std::sin(x[UnicycleModel::THETA]);
    const double dt = model_.dt(), v_max = model_.v_max(), a = u[UnicycleModel::A];
    for (int t = 0; t < config_.horizon; ++t) {
      const double v_mid = clip(x[UnicycleModel::V] + a * dt / 2.0, 0.0, v_max);
      x[UnicycleModel::X] += v_mid * c * dt;
      x[UnicycleModel::Y] += v_mid * s * dt;
      x[UnicycleModel::V] = clip(x[UnicycleModel::V] + a * dt, 0.0, v_max);
      traj(t, 0) = x[UnicycleModel::X];
      traj(t, 1) = x[UnicycleModel::Y];
    }
    return;
  }
  for (int t = 0; t < config_.horizon; ++t) {
    x = model_.f(x, u);
    traj(t, 0) = x[UnicycleModel::X];
    traj(t, 1) = x[UnicycleModel::Y];
  }
}

void CandidateGenerator::generate(HistoryView history, CandidateSet& out) const {
  const int n = static_cast<int>(history.size());
  if (n < 3 || n > kMaxSteps) {
    throw InputError("history has " + std::to_string(n) + " points; the EKF needs 3 to " +
                     std::to_string(kMaxSteps));
  }
  const PredictorConfig& c = config_;
  Observations obs;
  build_observations(history, c, obs);
  filter(obs, out.state, out.covariance);

  // Representative controls: the mean of the last W controls u_{n-W}..u_{n-1}.
  const int w = std::min(c.control_window, n - 1);
  double a_sum = 0.0, omega_sum = 0.0;
  for (int i = n - w; i < n; ++i) {
    a_sum += obs.u[i][0];
    omega_sum += obs.u[i][1];
  }
  const double a_rep = a_sum / w;
  const double omega_rep = omega_sum / w;
  out.a_rep = a_rep;
  out.omega_rep = omega_rep;

  out.controls[kCv] = UnicycleModel::Control(0.0, 0.0);
  out.controls[kAccel] = UnicycleModel::Control(std::max(a_rep, c.accel_min), 0.0);
  out.controls[kDecel] = UnicycleModel::Control(std::min(a_rep, c.decel_max), 0.0);
  out.controls[kLeft] = UnicycleModel::Control(0.0, std::max(omega_rep, c.left_min));
  out.controls[kRight] = UnicycleModel::Control(0.0, std::min(omega_rep, c.right_max));

  // C_k: f applied 1..T times from x_hat (x_hat itself is not part of C_k).
  for (int k = 0; k < kNumModes; ++k) rollout(out.state, out.controls[k], out.candidates[k]);

  const double abs_a = std::abs(a_rep), abs_w = std::abs(omega_rep);
  auto& s = out.mode_scores;
  s[kCv] = c.cv_bias - abs_a / c.cv_a_scale - abs_w / c.cv_omega_scale;
  s[kAccel] = (a_rep - c.a_thr) / c.long_a_scale - abs_w / c.long_omega_scale;
  s[kDecel] = (-a_rep - c.a_thr) / c.long_a_scale - abs_w / c.long_omega_scale;
  s[kLeft] = (omega_rep - c.omega_thr) / c.turn_omega_scale - abs_a / c.turn_a_scale;
  s[kRight] = (-omega_rep - c.omega_thr) / c.turn_omega_scale - abs_a / c.turn_a_scale;
  const double smax = *std::max_element(s.begin(), s.end());
  double total = 0.0;
  for (int k = 0; k < kNumModes; ++k) {
    out.mode_probs[k] = std::exp(s[k] - smax);  // shifted for stability; softmax is unchanged
    total += out.mode_probs[k];
  }
  for (double& p : out.mode_probs) p /= total;

  const auto& P = out.covariance;
  out.motion_summary = {out.state[UnicycleModel::V], a_rep, omega_rep, std::sqrt(P(0, 0) + P(1, 1)),
                        std::sqrt(P(3, 3))};
}

CandidateSet CandidateGenerator::generate(HistoryView history) const {
  CandidateSet out;
  generate(history, out);
  return out;
}

void validate_history(HistoryView history, int expected) {
  const int n = static_cast<int>(history.size());
  if (expected > 0 && n != expected) {
    throw InputError("history has " + std::to_string(n) + " points, expected " +
                     std::to_string(expected));
  }
  if (n < 3) throw InputError("history has " + std::to_string(n) + " points, need at least 3");
  if (n > kMaxSteps) {
    throw InputError("history has " + std::to_string(n) + " points, at most " +
                     std::to_string(kMaxSteps) + " are supported");
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(history[i].x()) || !std::isfinite(history[i].y())) {
      throw InputError("history point " + std::to_string(i) + " is not finite");
    }
  }
}

}  // namespace trajfuse
