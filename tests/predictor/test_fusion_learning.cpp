// Training learns: on synthetic data where the right candidate is predictable
// from the motion, the fused held-out ADE closes at least half of the gap
// between the baseline and the oracle (both computed here from the data).
#include <gtest/gtest.h>

#include <algorithm>

#include "predictor/checkpoint.hpp"
#include "predictor/fusion_pipeline.hpp"
#include "tests/predictor/test_fusion_fixture.hpp"

namespace trajfuse {
namespace {

double ade(const Trajectory& a, const std::vector<Point2>& truth) {
  double sum = 0;
  for (int t = 0; t < a.rows(); ++t) sum += (a.row(t).transpose() - truth[t]).norm();
  return sum / static_cast<double>(a.rows());
}

TEST(FusionTraining, ClosesAtLeastHalfTheGapBetweenBaselineAndOracle) {
  FusionConfig config;
  config.hidden = {32, 32};
  config.epochs = 12;
  config.batch_size = 128;
  const PredictorConfig predictor;
  const FeatureBuilder builder(predictor, config.frame);
  const test::SyntheticSet train = test::make_synthetic_set("train", 2000, 101);
  const test::SyntheticSet held = test::make_synthetic_set("held", 500, 202);
  const double beta = config.objective.smooth_l1_beta;
  FusionModel model = train_fusion(predictor, config, test::synthetic_dataset(train, builder, beta),
                                   test::synthetic_dataset(held, builder, beta));

  // Baseline and oracle straight from the samples, world frame: the oracle
  // takes, per sample, the best of C_0 and the five EKF candidates.
  const CandidateGenerator generator(predictor);
  FusionPipeline pipeline(model);
  double baseline_ade = 0, oracle_ade = 0, fused_ade = 0;
  for (std::size_t i = 0; i < held.samples.size(); ++i) {
    const Sample& s = held.samples[i];
    const Trajectory& c0 = held.baselines[i].most_probable();
    const CandidateSet ekf = generator.generate(s.history);
    double best = ade(c0, s.future);
    for (const auto& c : ekf.candidates) best = std::min(best, ade(c, s.future));
    baseline_ade += ade(c0, s.future);
    oracle_ade += best;
    fused_ade += ade(pipeline.fuse(s.history, c0).fused, s.future);
  }
  const double n = static_cast<double>(held.samples.size());
  baseline_ade /= n;
  oracle_ade /= n;
  fused_ade /= n;
  ASSERT_GT(baseline_ade - oracle_ade, 0.5) << "the synthetic set should leave a real gap";
  EXPECT_LE(fused_ade, baseline_ade - 0.5 * (baseline_ade - oracle_ade))
      << "baseline " << baseline_ade << " oracle " << oracle_ade << " fused " << fused_ade;
  EXPECT_NEAR(model.training.heldout_baseline_ade, baseline_ade, 1e-9);
  EXPECT_NEAR(model.training.heldout_oracle_ade, oracle_ade, 1e-9);
}

TEST(FusionTraining, KeepsTheEpochWithTheLowestHeldOutAde) {
  const FusionModel m = test::small_trained_model();
  ASSERT_EQ(m.training.history.size(), 3u);
  int best = 1;
  for (const auto& e : m.training.history) {
    if (e.heldout_ade < m.training.history[best - 1].heldout_ade) best = e.epoch;
  }
  EXPECT_EQ(m.training.best_epoch, best);
  // The per-epoch value is computed in float, the summary in double.
  EXPECT_NEAR(m.training.heldout_ade, m.training.history[best - 1].heldout_ade, 1e-4);
}

TEST(FusionTraining, SameDataAndSeedGiveByteIdenticalCheckpointsWithTwoThreads) {
  ASSERT_EQ(test::small_fusion_config().threads, 2);
  EXPECT_EQ(checkpoint_to_text(test::small_trained_model()), checkpoint_to_text(test::small_trained_model()));
}

TEST(FusionTraining, DifferentSeedGivesADifferentNetwork) {
  FusionConfig c = test::small_fusion_config();
  c.seed = 1;
  const PredictorConfig p;
  const FeatureBuilder builder(p, c.frame);
  const FusionModel other = train_fusion(p, c, test::synthetic_dataset(test::make_synthetic_set("t", 300, 21), builder, 1.0),
                                         test::synthetic_dataset(test::make_synthetic_set("h", 100, 22), builder, 1.0));
  EXPECT_FALSE((other.network.tensor(0) == test::small_trained_model().network.tensor(0)).all());
}

}  // namespace
}  // namespace trajfuse
