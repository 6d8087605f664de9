#include "predictor/dense_vector_forward.hpp"

#include <algorithm>

namespace trajfuse {

namespace {

// y = b + sum_j x_j W[:, j], then ReLU when asked. W column-major (out x in).
// The loop over `out` is the vectorised one; each y_r sums its terms in the
// order j = 0, 1, ... in every variant, so both clones give the same bits.
__attribute__((target_clones("avx2", "default"))) void affine(const double* w, const double* b, const double* x,
                                                               int out, int in, bool relu, double* y) {
  for (int r = 0; r < out; ++r) y[r] = b[r];
  for (int j = 0; j < in; ++j) {
    const double xj = x[j];
    const double* col = w + static_cast<std::ptrdiff_t>(j) * out;
    for (int r = 0; r < out; ++r) y[r] += xj * col[r];
  }
  if (relu) {
    for (int r = 0; r < out; ++r) y[r] = std::max(y[r], 0.0);
  }
}

}  // namespace

DenseVectorForward::DenseVectorForward(const DenseNetwork<double>& network) : sizes_(network.sizes()) {
  for (int l = 0; l < network.num_layers(); ++l) {
    weights_.emplace_back(network.layer(l).weight);  // row-major -> column-major copy
    biases_.emplace_back(network.layer(l).bias);
    buffers_.emplace_back(Eigen::VectorXd::Zero(network.layer(l).weight.rows()));
  }
}

std::span<const double> DenseVectorForward::forward(std::span<const double> x) {
  const double* in = x.data();
  const int n = static_cast<int>(weights_.size());
  for (int l = 0; l < n; ++l) {
    const auto& W = weights_[l];
    affine(W.data(), biases_[l].data(), in, static_cast<int>(W.rows()), static_cast<int>(W.cols()), l + 1 < n,
           buffers_[l].data());
    in = buffers_[l].data();
  }
  return {buffers_.back().data(), static_cast<std::size_t>(buffers_.back().size())};
}

}  // namespace trajfuse
