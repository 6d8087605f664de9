#pragma once
// The unicycle transition f(x, u) and its Jacobian side by side (method.md
// section 3), midpoint-integrated over one step dt.
#include <Eigen/Core>
#include <cmath>

#include "predictor/math.hpp"

namespace trajfuse {

class UnicycleModel {
 public:
  enum StateIndex { X = 0, Y = 1, THETA = 2, V = 3 };
  enum ControlIndex { A = 0, OMEGA = 1 };
  using State = Eigen::Vector4d;
  using Control = Eigen::Vector2d;
  using Covariance = Eigen::Matrix4d;
  using Jacobian = Eigen::Matrix4d;

  UnicycleModel(double dt, double v_max) : dt_(dt), v_max_(v_max) {}

  State f(const State& x, const Control& u) const {
    const double theta_mid = x[THETA] + u[OMEGA] * dt_ / 2.0;
    const double v_mid = clip(x[V] + u[A] * dt_ / 2.0, 0.0, v_max_);
    State next;
    next[X] = x[X] + v_mid * std::cos(theta_mid) * dt_;
    next[Y] = x[Y] + v_mid * std::sin(theta_mid) * dt_;
    next[THETA] = wrap_angle(x[THETA] + u[OMEGA] * dt_);
    next[V] = clip(x[V] + u[A] * dt_, 0.0, v_max_);
    return next;
  }

  // df/dx at (x, u). The clip on v_mid is differentiated as the identity
  // (method.md section 3), so the entries keep their form when it is active.
  Jacobian jacobian(const State& x, const Control& u) const {
    const double theta_mid = x[THETA] + u[OMEGA] * dt_ / 2.0;
    const double v_mid = clip(x[V] + u[A] * dt_ / 2.0, 0.0, v_max_);
    const double c = std::cos(theta_mid), s = std::sin(theta_mid);
    Jacobian F = Jacobian::Identity();
    F(X, THETA) = -v_mid * s * dt_;
    F(X, V) = c * dt_;
    F(Y, THETA) = v_mid * c * dt_;
    F(Y, V) = s * dt_;
    return F;
  }

  // f and its Jacobian at once, sharing the trigonometry (the EKF's predict
  // step needs both; the results equal f() and jacobian() bit for bit).
  State f_with_jacobian(const State& x, const Control& u, Jacobian& F) const {
    const double theta_mid = x[THETA] + u[OMEGA] * dt_ / 2.0;
    const double v_mid = clip(x[V] + u[A] * dt_ / 2.0, 0.0, v_max_);
    const double c = std::cos(theta_mid), s = std::sin(theta_mid);
    F = Jacobian::Identity();
    F(X, THETA) = -v_mid * s * dt_;
    F(X, V) = c * dt_;
    F(Y, THETA) = v_mid * c * dt_;
    F(Y, V) = s * dt_;
    State next;
    next[X] = x[X] + v_mid * c * dt_;
    next[Y] = x[Y] + v_mid * s * dt_;
    next[THETA] = wrap_angle(x[THETA] + u[OMEGA] * dt_);
    next[V] = clip(x[V] + u[A] * dt_, 0.0, v_max_);
    return next;
  }

  // Innovation z - x with the heading difference wrapped.
  State residual(const State& z, const State& x) const {
    State y = z - x;
    y[THETA] = wrap_angle(y[THETA]);
    return y;
  }

  // Keeps a corrected state in the model's domain.
  void normalize(State& x) const {
    x[THETA] = wrap_angle(x[THETA]);
    x[V] = clip(x[V], 0.0, v_max_);
  }

  double dt() const { return dt_; }
  double v_max() const { return v_max_; }

 private:
  double dt_;
  double v_max_;
};

}  // namespace trajfuse
