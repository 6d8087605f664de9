// The inference kernel (predictor/dense_vector_forward.*): every tile shape
// (4, 2 and 1 agents at a time, output counts that are and are not
// multiples of 8, 16 and 32) gives each agent the very bits it gets alone,
// and the training network's Eigen forward pass to rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "predictor/dense_network.hpp"
#include "predictor/dense_rng.hpp"
#include "predictor/dense_vector_forward.hpp"

namespace trajfuse {
namespace {

DenseNetwork<double> network_with_biases(const std::vector<int>& sizes, std::uint64_t seed) {
  DenseNetwork<double> net(sizes);
  net.initialize(seed);
  SeededRandom rng(seed + 1);
  for (int l = 0; l < net.num_layers(); ++l) {
    auto& b = net.layer(l).bias;
    for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = rng.uniform(-0.5, 0.5);
  }
  return net;
}

Eigen::MatrixXd inputs(int rows, int cols, std::uint64_t seed) {
  SeededRandom rng(seed);
  Eigen::MatrixXd x(rows, cols);
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    for (Eigen::Index r = 0; r < x.rows(); ++r) x(r, c) = rng.uniform(-2.0, 2.0);
  }
  return x;
}

TEST(DenseVectorForward, EveryBatchWidthGivesEachAgentItsOwnBitsAndTheTrainingForward) {
  // 146 -> 128 -> 128 -> 9 is the default's shape; 13 -> 24 -> 5 has no
  // full 32-output tile and a ragged 8-output one.
  for (const std::vector<int>& sizes : {std::vector<int>{146, 128, 128, 9}, std::vector<int>{13, 24, 5}}) {
    const DenseNetwork<double> net = network_with_biases(sizes, 17);
    DenseVectorForward single(net), batch(net);
    DenseWorkspace<double> ws;
    for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 32}) {
      const Eigen::MatrixXd x = inputs(sizes.front(), n, 100 + static_cast<std::uint64_t>(n));
      const Eigen::MatrixXd got = batch.forward_batch(x).leftCols(n);
      const Eigen::MatrixXd want = net.forward(x, ws);
      for (int c = 0; c < n; ++c) {
        const Eigen::VectorXd col = x.col(c);
        const auto alone = single.forward({col.data(), static_cast<std::size_t>(col.size())});
        for (int r = 0; r < sizes.back(); ++r) {
          EXPECT_EQ(got(r, c), alone[r]) << "width " << n << " agent " << c << " output " << r;
          EXPECT_NEAR(got(r, c), want(r, c), 1e-12 * (1.0 + std::abs(want(r, c)))) << n << " " << c << " " << r;
        }
      }
    }
  }
}

}  // namespace
}  // namespace trajfuse
