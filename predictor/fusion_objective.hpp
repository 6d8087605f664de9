#pragma once
// The training objective of method.md section 8 and its gradient with respect
// to the logits, for a batch (one column per sample, feature frame):
//   f_i = SmoothL1(y_hat_i, Y_i) averaged over the 2T numbers,
//   b_i = the same for C_0, k*_i = argmin_k ADE(C_k, Y_i) (lowest k on ties),
//   L = mean(f) + l_ce CE(l, k*) + l_base mean(1 - w_0)
//       + l_guard mean(max(0, f - b - guard_margin)).
// With `sample_weight` (extended variant, regime balance) every term of
// sample i is multiplied by its weight; without it the arithmetic is the
// paper's, operation for operation.
// Generic over the scalar so that the gradient check runs in double.
#include <Eigen/Core>
#include <cmath>
#include <span>

#include "predictor/dense_network.hpp"
#include "predictor/fusion_config.hpp"

namespace trajfuse {

// Each term already multiplied by the batch scale (1/B), so shards of one
// batch add up to the batch's mean.
struct ObjectiveTerms {
  double smooth_l1 = 0.0;
  double cross_entropy = 0.0;
  double baseline_retention = 0.0;
  double guard = 0.0;

  double total(const FusionObjectiveConfig& c) const {
    return smooth_l1 + c.l_ce * cross_entropy + c.l_base * baseline_retention + c.l_guard * guard;
  }
  ObjectiveTerms& operator+=(const ObjectiveTerms& o) {
    smooth_l1 += o.smooth_l1;
    cross_entropy += o.cross_entropy;
    baseline_retention += o.baseline_retention;
    guard += o.guard;
    return *this;
  }
};

// SmoothL1 with parameter beta: 0.5 d^2 / beta below beta, |d| - beta / 2 above.
template <class Scalar>
Scalar smooth_l1(Scalar d, Scalar beta) {
  const Scalar a = std::abs(d);
  return a < beta ? Scalar(0.5) * d * d / beta : a - Scalar(0.5) * beta;
}
template <class Scalar>
Scalar smooth_l1_derivative(Scalar d, Scalar beta) {
  if (std::abs(d) < beta) return d / beta;
  return d > 0 ? Scalar(1) : Scalar(-1);
}

// Mean SmoothL1 over the numbers of two flattened trajectories.
template <class A, class B>
double mean_smooth_l1(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& y, double beta) {
  double sum = 0.0;
  for (Eigen::Index j = 0; j < a.size(); ++j) sum += smooth_l1<double>(a(j) - y(j), beta);
  return sum / static_cast<double>(a.size());
}

// ADE over flattened time-major trajectories (x_1, y_1, ..., x_T, y_T).
template <class A, class B>
double flat_ade(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& y) {
  const Eigen::Index steps = a.size() / 2;
  double sum = 0.0;
  for (Eigen::Index t = 0; t < steps; ++t) {
    sum += std::hypot(static_cast<double>(a(2 * t) - y(2 * t)), static_cast<double>(a(2 * t + 1) - y(2 * t + 1)));
  }
  return sum / static_cast<double>(steps);
}
template <class A, class B>
double flat_fde(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& y) {
  const Eigen::Index last = a.size() - 2;
  return std::hypot(static_cast<double>(a(last) - y(last)), static_cast<double>(a(last + 1) - y(last + 1)));
}

// k* = argmin_k ADE(C_k, Y), lowest k on ties. `candidates` stacks C_0..C_{K-1}
// (each 2T numbers) in one column.
template <class C, class Y>
int oracle_label(const Eigen::MatrixBase<C>& candidates, const Eigen::MatrixBase<Y>& target) {
  const Eigen::Index n = target.size();
  const Eigen::Index count = candidates.size() / n;
  int best = 0;
  double best_ade = 0.0;
  for (Eigen::Index k = 0; k < count; ++k) {
    const double ade = flat_ade(candidates.segment(k * n, n), target);
    if (k == 0 || ade < best_ade) {
      best = static_cast<int>(k);
      best_ade = ade;
    }
  }
  return best;
}

// One batch. logits: K x B; candidates: (K * 2T) x B; targets: 2T x B;
// baseline_loss: b_i; oracle: k*_i; scale: 1 / (whole batch size). When
// `d_logits` is given it receives dL/d(logits) (K x B, already scaled).
template <class Scalar, class DL, class DC, class DY>
ObjectiveTerms fusion_objective(const Eigen::MatrixBase<DL>& logits,
                                const Eigen::MatrixBase<DC>& candidates,
                                const Eigen::MatrixBase<DY>& targets,
                                std::span<const Scalar> baseline_loss, std::span<const int> oracle,
                                const FusionObjectiveConfig& config, double scale,
                                BatchMatrix<Scalar>* d_logits,
                                std::span<const double> sample_weight = {}) {
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 64, 1>;
  const Eigen::Index K = logits.rows();
  const Eigen::Index n = targets.rows();
  const Scalar beta = static_cast<Scalar>(config.smooth_l1_beta);
  ObjectiveTerms terms;
  if (d_logits) d_logits->resize(K, logits.cols());
  Vec w(K), dw(K), y_hat(n), g(n);
  for (Eigen::Index i = 0; i < logits.cols(); ++i) {
    const double sc = sample_weight.empty() ? scale : scale * sample_weight[static_cast<std::size_t>(i)];
    const Scalar s = static_cast<Scalar>(sc);
    // w = softmax(l); log w_{k*} for the cross-entropy, both shifted by max(l).
    const Scalar m = logits.col(i).maxCoeff();
    Scalar total(0);
    for (Eigen::Index k = 0; k < K; ++k) {
      w(k) = std::exp(logits(k, i) - m);
      total += w(k);
    }
    w /= total;
    const int label = oracle[i];
    const Scalar ce = -(logits(label, i) - m - std::log(total));

    y_hat.setZero();
    for (Eigen::Index k = 0; k < K; ++k) y_hat += w(k) * candidates.col(i).segment(k * n, n);
    Scalar f(0);
    for (Eigen::Index j = 0; j < n; ++j) f += smooth_l1<Scalar>(y_hat(j) - targets(j, i), beta);
    f /= static_cast<Scalar>(n);
    const Scalar excess = f - baseline_loss[i] - static_cast<Scalar>(config.guard_margin);
    const bool guard_active = excess > Scalar(0);

    terms.smooth_l1 += sc * static_cast<double>(f);
    terms.cross_entropy += sc * static_cast<double>(ce);
    terms.baseline_retention += sc * static_cast<double>(Scalar(1) - w(0));
    terms.guard += guard_active ? sc * static_cast<double>(excess) : 0.0;

    if (!d_logits) continue;
    // dL/df_i = s (1 + l_guard [guard active]); df_i/dy_hat_j = sl1'(d_j) / n.
    const Scalar df = s * (Scalar(1) + (guard_active ? static_cast<Scalar>(config.l_guard) : Scalar(0)));
    for (Eigen::Index j = 0; j < n; ++j) {
      g(j) = df * smooth_l1_derivative<Scalar>(y_hat(j) - targets(j, i), beta) / static_cast<Scalar>(n);
    }
    // dL/dw_k = g . C_k, plus the retention term's -s l_base on w_0.
    for (Eigen::Index k = 0; k < K; ++k) dw(k) = g.dot(candidates.col(i).segment(k * n, n));
    dw(0) -= s * static_cast<Scalar>(config.l_base);
    // Softmax Jacobian: dL/dl_k = w_k (dL/dw_k - w . dL/dw); CE adds s l_ce (w_k - [k = k*]).
    const Scalar wdw = w.dot(dw);
    for (Eigen::Index k = 0; k < K; ++k) {
      (*d_logits)(k, i) = w(k) * (dw(k) - wdw) +
                          s * static_cast<Scalar>(config.l_ce) * (w(k) - (k == label ? Scalar(1) : Scalar(0)));
    }
  }
  return terms;
}

}  // namespace trajfuse
