#pragma once
// A generic extended Kalman filter over any model with f_with_jacobian,
// residual and normalize (see UnicycleModel), full-state observation H = I. Fixed-size
// Eigen types throughout: no allocation per step.
#include <Eigen/Core>
#include <Eigen/LU>

namespace trajfuse {

template <class Model>
class Ekf {
 public:
  using State = typename Model::State;
  using Control = typename Model::Control;
  using Covariance = typename Model::Covariance;

  Ekf(const Model& model, const Covariance& process_noise, const Covariance& observation_noise)
      : model_(model), q_(process_noise), r_(observation_noise) {}

  void reset(const State& x0, const Covariance& p0) {
    x_ = x0;
    p_ = p0;
  }

  // x- = f(x, u), P- = F P F^T + Q (method.md section 4).
  void predict(const Control& u) {
    typename Model::Jacobian F;
    x_ = model_.f_with_jacobian(x_, u, F);
    p_ = F * p_ * F.transpose() + q_;
  }

  // H = I: S = P- + R, K = P- S^-1, P = (I - K) P-, then symmetrised.
  void update(const State& z) {
    const State y = model_.residual(z, x_);
    const Covariance S = p_ + r_;
    const Covariance K = p_ * S.inverse();
    x_ = x_ + K * y;
    model_.normalize(x_);
    p_ = (Covariance::Identity() - K) * p_;
    p_ = ((p_ + p_.transpose()) / 2.0).eval();
  }

  const State& state() const { return x_; }
  const Covariance& covariance() const { return p_; }

 private:
  Model model_;
  Covariance q_;
  Covariance r_;
  State x_ = State::Zero();
  Covariance p_ = Covariance::Identity();
};

}  // namespace trajfuse
