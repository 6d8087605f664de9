#pragma once
// Inference-only forward pass of a DenseNetwork<double> for the hot paths
// (one agent, or the agents of one tick). The weights are kept column-major;
// on CPUs with AVX2 and FMA a register-tiled kernel (8 outputs x 4 agents)
// runs, elsewhere a portable loop. Each output sums its terms in input order
// either way; results equal DenseNetwork::forward up to rounding (FMA and
// summation order), far inside the 1e-9 the method asks of two implementations.
#include <Eigen/Core>
#include <span>
#include <vector>

#include "predictor/dense_network.hpp"

namespace trajfuse {

class DenseVectorForward {
 public:
  explicit DenseVectorForward(const DenseNetwork<double>& network);
  // x: input_size() numbers. Returns the output_size() logits (owned here,
  // valid until the next call). Never allocates.
  std::span<const double> forward(std::span<const double> x);
  // x: input_size() x n, one agent per column. Returns output_size() x m
  // logits with m >= n (only the first n columns are this call's); valid until
  // the next call. Allocates only when n exceeds every earlier call's.
  const Eigen::MatrixXd& forward_batch(const Eigen::MatrixXd& x);
  int input_size() const { return sizes_.front(); }
  int output_size() const { return sizes_.back(); }

 private:
  std::vector<int> sizes_;
  std::vector<Eigen::MatrixXd> weights_;  // column-major copies, out x in
  void run(const double* x, int n);
  std::vector<Eigen::VectorXd> biases_;
  std::vector<Eigen::MatrixXd> buffers_;  // per layer, output_size x (widest batch so far)
};

}  // namespace trajfuse
