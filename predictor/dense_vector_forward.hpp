#pragma once
// Forward pass of one input vector through a DenseNetwork<double>, for the
// single-agent hot path (the online loop calls it per agent per tick). The
// weights are kept column-major so each layer is a sum of scaled columns,
// which vectorises without reassociating any sum; the kernel is compiled
// twice (AVX2 and baseline x86-64) and picked at load time by the CPU.
// Results equal DenseNetwork::forward up to floating-point summation order.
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
  int input_size() const { return sizes_.front(); }
  int output_size() const { return sizes_.back(); }

 private:
  std::vector<int> sizes_;
  std::vector<Eigen::MatrixXd> weights_;  // column-major copies, out x in
  std::vector<Eigen::VectorXd> biases_;
  std::vector<Eigen::VectorXd> buffers_;
};

}  // namespace trajfuse
