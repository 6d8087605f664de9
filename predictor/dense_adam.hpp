#pragma once
// Adam (Kingma and Ba 2015) with bias correction, over the parameter tensors
// of a DenseNetwork (method.md section 8: lr 1e-3, betas 0.9/0.999, eps 1e-8).
#include <cmath>

#include "predictor/dense_network.hpp"

namespace trajfuse {

struct AdamConfig {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
};

template <class Scalar>
class Adam {
 public:
  Adam(const DenseNetwork<Scalar>& shape, const AdamConfig& config)
      : config_(config), m_(shape.zeros_like()), v_(shape.zeros_like()) {}

  // m = b1 m + (1-b1) g; v = b2 v + (1-b2) g^2;
  // p -= lr * (m / (1-b1^t)) / (sqrt(v / (1-b2^t)) + eps).
  void step(DenseNetwork<Scalar>& params, const DenseNetwork<Scalar>& grad) {
    ++t_;
    const Scalar b1 = static_cast<Scalar>(config_.beta1);
    const Scalar b2 = static_cast<Scalar>(config_.beta2);
    const Scalar c1 = static_cast<Scalar>(1.0 - std::pow(config_.beta1, t_));
    const Scalar c2 = static_cast<Scalar>(1.0 - std::pow(config_.beta2, t_));
    const Scalar lr = static_cast<Scalar>(config_.learning_rate);
    const Scalar eps = static_cast<Scalar>(config_.eps);
    for (int i = 0; i < params.num_tensors(); ++i) {
      auto p = params.tensor(i);
      auto g = grad.tensor(i);
      auto m = m_.tensor(i);
      auto v = v_.tensor(i);
      m = b1 * m + (Scalar(1) - b1) * g;
      v = b2 * v + (Scalar(1) - b2) * g.square();
      p -= lr * (m / c1) / ((v / c2).sqrt() + eps);
    }
  }

  int steps() const { return t_; }

 private:
  AdamConfig config_;
  DenseNetwork<Scalar> m_;
  DenseNetwork<Scalar> v_;
  int t_ = 0;
};

}  // namespace trajfuse
