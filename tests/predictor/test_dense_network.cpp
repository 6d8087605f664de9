// The dense network module: forward pass against hand arithmetic, backward
// against finite differences, seeded initialisation, softmax, Adam.
#include <gtest/gtest.h>

#include <cmath>

#include "predictor/dense_adam.hpp"
#include "predictor/dense_network.hpp"

namespace trajfuse {
namespace {

DenseNetwork<double> tiny_network() {
  // 2 -> 2 (ReLU) -> 1
  DenseNetwork<double> net({2, 2, 1});
  net.layer(0).weight << 1.0, -2.0,
                         0.5, 0.25;
  net.layer(0).bias << 0.5, -1.0;
  net.layer(1).weight << 3.0, -1.0;
  net.layer(1).bias << 0.1;
  return net;
}

TEST(DenseNetwork, ForwardMatchesHandArithmeticWithReluOnHiddenLayersOnly) {
  const DenseNetwork<double> net = tiny_network();
  BatchMatrix<double> x(2, 2);
  x << 1.0, 4.0,   // column 0 = (1, 2), column 1 = (4, -1)
       2.0, -1.0;
  DenseWorkspace<double> ws;
  const BatchMatrix<double>& y = net.forward(x, ws);
  // Column 0: z = (1 - 4 + 0.5, 0.5 + 0.5 - 1) = (-2.5, 0) -> relu (0, 0) -> 0.1.
  // Column 1: z = (4 + 2 + 0.5, 2 - 0.25 - 1) = (6.5, 0.75) -> 19.5 - 0.75 + 0.1.
  ASSERT_EQ(y.rows(), 1);
  ASSERT_EQ(y.cols(), 2);
  EXPECT_DOUBLE_EQ(y(0, 0), 0.1);
  EXPECT_DOUBLE_EQ(y(0, 1), 18.85);
}

TEST(DenseNetwork, LinearOutputLayerCanBeNegative) {
  DenseNetwork<double> net = tiny_network();
  net.layer(1).bias << -5.0;
  BatchMatrix<double> x(2, 1);
  x << 1.0, 2.0;
  DenseWorkspace<double> ws;
  EXPECT_DOUBLE_EQ(net.forward(x, ws)(0, 0), -5.0);
}

TEST(DenseNetwork, BackwardMatchesCentralFiniteDifferencesForEveryTensor) {
  // Loss = sum(c .* logits) for fixed random c, so dL/dlogits = c.
  DenseNetwork<double> net({5, 7, 4, 3});
  net.initialize(3);
  for (int i = 1; i < net.num_tensors(); i += 2) net.tensor(i).setRandom();  // non-zero biases
  const BatchMatrix<double> x = BatchMatrix<double>::Random(5, 9);
  const BatchMatrix<double> c = BatchMatrix<double>::Random(3, 9);
  DenseWorkspace<double> ws;
  auto loss = [&](const DenseNetwork<double>& n) { return (n.forward(x, ws).array() * c.array()).sum(); };
  net.forward(x, ws);
  DenseNetwork<double> grad = net.zeros_like();
  net.backward(x, ws, c, grad);
  const double h = 1e-6;
  for (int t = 0; t < net.num_tensors(); ++t) {
    for (Eigen::Index i = 0; i < net.tensor(t).size(); ++i) {
      DenseNetwork<double> plus = net, minus = net;
      plus.tensor(t)(i) += h;
      minus.tensor(t)(i) -= h;
      const double numeric = (loss(plus) - loss(minus)) / (2 * h);
      EXPECT_NEAR(grad.tensor(t)(i), numeric, 1e-7 * (1.0 + std::abs(numeric)))
          << net.tensor_name(t) << " entry " << i;
    }
  }
}

TEST(DenseNetwork, InitializationIsSeededHeUniformWithZeroBias) {
  DenseNetwork<double> a({99, 128, 6}), b({99, 128, 6}), c({99, 128, 6});
  a.initialize(5);
  b.initialize(5);
  c.initialize(6);
  for (int t = 0; t < a.num_tensors(); ++t) EXPECT_TRUE((a.tensor(t) == b.tensor(t)).all());
  EXPECT_FALSE((a.tensor(0) == c.tensor(0)).all());
  for (int l = 0; l < a.num_layers(); ++l) {
    const auto& w = a.layer(l).weight;
    const double bound = std::sqrt(6.0 / static_cast<double>(w.cols()));
    EXPECT_LE(w.cwiseAbs().maxCoeff(), bound);
    // Uniform on [-bound, bound]: mean 0, variance bound^2 / 3 (to sampling error).
    const double n = static_cast<double>(w.size());
    EXPECT_NEAR(w.mean(), 0.0, 4.0 * bound / std::sqrt(3.0 * n));
    EXPECT_NEAR(w.array().square().mean(), bound * bound / 3.0, 0.1 * bound * bound / 3.0);
    EXPECT_TRUE(a.layer(l).bias.isZero());
  }
}

TEST(DenseNetwork, TensorsAreWeightsThenBiasPerLayer) {
  const DenseNetwork<double> net({3, 4, 2});
  ASSERT_EQ(net.num_tensors(), 4);
  EXPECT_EQ(net.tensor(0).size(), 12);
  EXPECT_EQ(net.tensor(1).size(), 4);
  EXPECT_EQ(net.tensor(2).size(), 8);
  EXPECT_EQ(net.tensor(3).size(), 2);
  EXPECT_EQ(net.num_parameters(), 26);
  EXPECT_EQ(net.tensor_name(2), "layers[1].weight");
  EXPECT_EQ(net.sizes(), (std::vector<int>{3, 4, 2}));
}

TEST(DenseNetwork, FloatCastKeepsShapesAndRoundsValues) {
  DenseNetwork<double> net({4, 3, 2});
  net.initialize(1);
  const DenseNetwork<float> f = net.cast<float>();
  EXPECT_EQ(f.sizes(), net.sizes());
  EXPECT_EQ(f.layer(0).weight(1, 2), static_cast<float>(net.layer(0).weight(1, 2)));
}

TEST(Softmax, ColumnsArePositiveSumToOneAndSurviveHugeLogits) {
  BatchMatrix<double> logits(3, 2), w(3, 2);
  logits << 1.0, 1000.0,
            2.0, 1000.0,
            3.0, -1000.0;
  softmax_columns<double>(logits, w);
  const double e = std::exp(1.0);
  EXPECT_NEAR(w(0, 0), 1.0 / (1.0 + e + e * e), 1e-15);
  EXPECT_NEAR(w(2, 0), e * e / (1.0 + e + e * e), 1e-15);
  EXPECT_DOUBLE_EQ(w(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(w(1, 1), 0.5);
  EXPECT_EQ(w(2, 1), 0.0);
  EXPECT_NEAR(w.col(0).sum(), 1.0, 1e-15);
}

TEST(Adam, FirstStepMovesEachParameterByLearningRateAgainstTheGradientSign) {
  // After one step m_hat = g and v_hat = g^2, so the update is lr g / (|g| + eps).
  DenseNetwork<double> net({2, 1});
  net.layer(0).weight << 1.0, 2.0;
  net.layer(0).bias << 3.0;
  DenseNetwork<double> grad = net.zeros_like();
  grad.layer(0).weight << 0.5, -4.0;
  grad.layer(0).bias << 0.0;
  AdamConfig c;
  c.learning_rate = 0.01;
  Adam<double> adam(net, c);
  adam.step(net, grad);
  EXPECT_NEAR(net.layer(0).weight(0, 0), 1.0 - 0.01 * 0.5 / (0.5 + 1e-8), 1e-15);
  EXPECT_NEAR(net.layer(0).weight(0, 1), 2.0 + 0.01 * 4.0 / (4.0 + 1e-8), 1e-15);
  EXPECT_DOUBLE_EQ(net.layer(0).bias(0), 3.0);
}

TEST(Adam, SecondStepFollowsTheBiasCorrectedMoments) {
  DenseNetwork<double> net({1, 1});
  net.layer(0).weight << 0.0;
  DenseNetwork<double> g = net.zeros_like();
  AdamConfig c;
  Adam<double> adam(net, c);
  g.layer(0).weight << 1.0;
  adam.step(net, g);
  g.layer(0).weight << 3.0;
  adam.step(net, g);
  // Hand recursion: m2 = 0.9*0.1*1 + 0.1*3 = 0.39, v2 = 0.999*0.001*1 + 0.001*9 = 0.009999.
  const double m_hat = 0.39 / (1 - 0.81), v_hat = 0.009999 / (1 - 0.998001);
  const double expected = -1e-3 * 1.0 / (1.0 + 1e-8) - 1e-3 * m_hat / (std::sqrt(v_hat) + 1e-8);
  EXPECT_NEAR(net.layer(0).weight(0, 0), expected, 1e-12);
}

TEST(DenseNetwork, RejectsEmptyOrNonPositiveSizes) {
  EXPECT_THROW(DenseNetwork<double>({4}), std::invalid_argument);
  EXPECT_THROW(DenseNetwork<double>({4, 0, 2}), std::invalid_argument);
}

}  // namespace
}  // namespace trajfuse
