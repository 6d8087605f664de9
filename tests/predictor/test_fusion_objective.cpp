// The section 8 objective: values by hand, the oracle label, and the
// gradient of the full objective through the network against central
// finite differences for every parameter tensor (double precision).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "predictor/dense_rng.hpp"
#include "predictor/fusion_objective.hpp"

namespace trajfuse {
namespace {

TEST(SmoothL1, QuadraticBelowBetaLinearAbove) {
  EXPECT_DOUBLE_EQ(smooth_l1(0.5, 1.0), 0.125);
  EXPECT_DOUBLE_EQ(smooth_l1(-3.0, 1.0), 2.5);
  EXPECT_DOUBLE_EQ(smooth_l1(1.0, 2.0), 0.25);
  EXPECT_DOUBLE_EQ(smooth_l1_derivative(-3.0, 1.0), -1.0);
  EXPECT_DOUBLE_EQ(smooth_l1_derivative(0.25, 1.0), 0.25);
}

TEST(OracleLabel, PicksLowestAdeAndLowestIndexOnTies) {
  Eigen::VectorXd target(4);
  target << 1, 0, 2, 0;
  Eigen::VectorXd c(12);
  c << 0, 0, 0, 0,   // C_0: ADE 1.5
       1, 1, 2, 1,   // C_1: ADE 1
       1, -1, 2, 1;  // C_2: ADE 1 (tie with C_1)
  EXPECT_EQ(oracle_label(c, target), 1);
  c.segment(8, 4) = target;
  EXPECT_EQ(oracle_label(c, target), 2);
}

TEST(FusionObjective, UniformLogitsGiveHandComputedTerms) {
  // One sample, horizon 1 (2 numbers), 3 candidates, zero logits: w = 1/3 each.
  // C_0 = (0, 0), C_1 = (3, 0), C_2 = (0, 3): y_hat = (1, 1). Y = (1, 0.5).
  // f = (SL1(0) + SL1(0.5)) / 2 = 0.0625; b = (SL1(-1) + SL1(-0.5)) / 2 = 0.3125.
  BatchMatrix<double> logits = BatchMatrix<double>::Zero(3, 1);
  BatchMatrix<double> cands(6, 1), target(2, 1);
  cands << 0, 0, 3, 0, 0, 3;
  target << 1, 0.5;
  std::vector<double> b = {0.3125};
  std::vector<int> k = {oracle_label(cands.col(0), target.col(0))};
  ASSERT_EQ(k[0], 0);  // ADEs: C_0 sqrt(1.25), C_1 sqrt(4.25), C_2 sqrt(7.25)
  FusionObjectiveConfig c;
  const ObjectiveTerms t = fusion_objective<double>(logits, cands, target, std::span<const double>(b),
                                                    std::span<const int>(k), c, 1.0, nullptr);
  EXPECT_DOUBLE_EQ(t.smooth_l1, 0.0625);
  EXPECT_NEAR(t.cross_entropy, std::log(3.0), 1e-15);
  EXPECT_NEAR(t.baseline_retention, 2.0 / 3.0, 1e-15);
  EXPECT_EQ(t.guard, 0.0);  // f < b
  EXPECT_NEAR(t.total(c), 0.0625 + 0.1 * std::log(3.0) + 0.05 * 2.0 / 3.0, 1e-15);
}

TEST(FusionObjective, GuardChargesOnlyTheExcessOverBaselinePlusMargin) {
  // Candidates all equal Y except C_0 exact: with uniform weights
  // y_hat = (0, 2/3 * 1) vs Y = (0, 0): f = SL1(2/3)/2 = (2/9)/2 = 1/9, b = 0.
  BatchMatrix<double> logits = BatchMatrix<double>::Zero(3, 1);
  BatchMatrix<double> cands(6, 1), target(2, 1);
  cands << 0, 0, 0, 1, 0, 1;
  target << 0, 0;
  std::vector<double> b = {0.0};
  std::vector<int> k = {0};
  FusionObjectiveConfig c;
  const ObjectiveTerms t = fusion_objective<double>(logits, cands, target, std::span<const double>(b),
                                                    std::span<const int>(k), c, 1.0, nullptr);
  EXPECT_NEAR(t.smooth_l1, 1.0 / 9.0, 1e-15);
  EXPECT_NEAR(t.guard, 1.0 / 9.0 - 0.05, 1e-15);
}

// A small random problem: network 99 -> 16 -> 12 -> 6, batch of 7 with
// candidates spread so some SmoothL1 residuals are beyond beta, and baseline
// losses set so the guard is active for some samples.
struct Problem {
  DenseNetwork<double> net{std::vector<int>{99, 16, 12, 6}};
  BatchMatrix<double> x, cands, target;
  std::vector<double> b;
  std::vector<int> k;
  FusionObjectiveConfig config;
};

Problem make_problem() {
  Problem p;
  p.net.initialize(11);
  SeededRandom rng(12);
  for (int i = 1; i < p.net.num_tensors(); i += 2) {
    for (Eigen::Index j = 0; j < p.net.tensor(i).size(); ++j) p.net.tensor(i)(j) = rng.uniform(-0.2, 0.2);
  }
  const int n = 7;
  p.x.resize(99, n);
  p.cands.resize(72, n);
  p.target.resize(12, n);
  for (Eigen::Index i = 0; i < p.x.size(); ++i) p.x(i) = rng.uniform(-1.5, 1.5);
  for (Eigen::Index i = 0; i < p.cands.size(); ++i) p.cands(i) = rng.uniform(-3, 3);
  for (Eigen::Index i = 0; i < p.target.size(); ++i) p.target(i) = rng.uniform(-3, 3);
  for (int i = 0; i < n; ++i) {
    p.b.push_back(i % 2 == 0 ? 0.05 : 2.0);  // small b: guard likely active
    p.k.push_back(oracle_label(p.cands.col(i), p.target.col(i)));
  }
  p.config.l_guard = 0.7;
  p.config.smooth_l1_beta = 0.8;
  return p;
}

double objective(const Problem& p, const DenseNetwork<double>& net, ObjectiveTerms* terms = nullptr) {
  DenseWorkspace<double> ws;
  const auto& logits = net.forward(p.x, ws);
  const ObjectiveTerms t = fusion_objective<double>(logits, p.cands, p.target, std::span<const double>(p.b),
                                                    std::span<const int>(p.k), p.config,
                                                    1.0 / static_cast<double>(p.x.cols()), nullptr);
  if (terms) *terms = t;
  return t.total(p.config);
}

TEST(FusionObjective, AnalyticGradientMatchesCentralDifferencesForEveryTensor) {
  const Problem p = make_problem();
  ObjectiveTerms terms;
  objective(p, p.net, &terms);
  ASSERT_GT(terms.guard, 0.0) << "the problem should exercise the guard term";

  DenseWorkspace<double> ws;
  const auto& logits = p.net.forward(p.x, ws);
  BatchMatrix<double> d_logits;
  fusion_objective<double>(logits, p.cands, p.target, std::span<const double>(p.b), std::span<const int>(p.k),
                           p.config, 1.0 / static_cast<double>(p.x.cols()), &d_logits);
  DenseNetwork<double> grad = p.net.zeros_like();
  p.net.backward(p.x, ws, d_logits, grad);

  const double h = 1e-5;
  for (int t = 0; t < p.net.num_tensors(); ++t) {
    Eigen::ArrayXd numeric(p.net.tensor(t).size());
    for (Eigen::Index i = 0; i < numeric.size(); ++i) {
      DenseNetwork<double> plus = p.net, minus = p.net;
      plus.tensor(t)(i) += h;
      minus.tensor(t)(i) -= h;
      numeric(i) = (objective(p, plus) - objective(p, minus)) / (2 * h);
    }
    const Eigen::ArrayXd analytic = grad.tensor(t);
    const double rel = (analytic - numeric).matrix().norm() /
                       std::max((analytic.matrix().norm() + numeric.matrix().norm()), 1e-300);
    EXPECT_LT(rel, 1e-5) << p.net.tensor_name(t);
    EXPECT_GT(analytic.abs().maxCoeff(), 0.0) << p.net.tensor_name(t) << " has no gradient at all";
  }
}

TEST(FusionObjective, ShardsOfABatchAddUpToTheWholeBatch) {
  const Problem p = make_problem();
  DenseWorkspace<double> ws;
  const BatchMatrix<double> logits = p.net.forward(p.x, ws);
  const double scale = 1.0 / 7.0;
  BatchMatrix<double> whole, left, right;
  const auto all = fusion_objective<double>(logits, p.cands, p.target, std::span<const double>(p.b),
                                            std::span<const int>(p.k), p.config, scale, &whole);
  auto part = fusion_objective<double>(logits.leftCols(3), p.cands.leftCols(3), p.target.leftCols(3),
                                       std::span<const double>(p.b).first(3), std::span<const int>(p.k).first(3),
                                       p.config, scale, &left);
  part += fusion_objective<double>(logits.rightCols(4), p.cands.rightCols(4), p.target.rightCols(4),
                                   std::span<const double>(p.b).last(4), std::span<const int>(p.k).last(4),
                                   p.config, scale, &right);
  EXPECT_NEAR(part.total(p.config), all.total(p.config), 1e-14);
  EXPECT_NEAR((whole.leftCols(3) - left).norm(), 0.0, 1e-15);
  EXPECT_NEAR((whole.rightCols(4) - right).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace trajfuse
