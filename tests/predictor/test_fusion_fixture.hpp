#pragma once
// A small trained fusion model shared by the checkpoint, pipeline and CLI tests.
#include "predictor/fusion_data.hpp"
#include "predictor/fusion_model.hpp"
#include "predictor/fusion_training.hpp"
#include "tests/predictor/test_fusion_synthetic.hpp"

namespace trajfuse::test {

inline FusionDataset synthetic_dataset(const SyntheticSet& set, const FeatureBuilder& builder, double beta) {
  std::vector<const Trajectory*> baselines;
  for (const auto& p : set.baselines) baselines.push_back(&p.most_probable());
  return build_fusion_dataset(builder, set.samples, baselines, beta, "synthetic");
}

inline FusionConfig small_fusion_config() {
  FusionConfig c;
  c.hidden = {16, 8};
  c.epochs = 3;
  c.batch_size = 64;
  return c;
}

inline FusionModel small_trained_model(FeatureFrame frame = FeatureFrame::kHeading) {
  FusionConfig c = small_fusion_config();
  c.frame = frame;
  const PredictorConfig p;
  const FeatureBuilder builder(p, c.frame);
  const double beta = c.objective.smooth_l1_beta;
  FusionModel m = train_fusion(p, c, synthetic_dataset(make_synthetic_set("t", 300, 21), builder, beta),
                               synthetic_dataset(make_synthetic_set("h", 100, 22), builder, beta));
  m.provenance = {{"note", "test"}};
  return m;
}

// Own car along +x at 10 m/s (5 m per 0.5 s step), now at (35, 0): omega_rep
// and a_rep are 0, so the candidates' floors decide.
inline std::vector<Point2> cruising_history() {
  std::vector<Point2> h;
  for (int i = 0; i < 8; ++i) h.emplace_back(5.0 * i, 0.0);
  return h;
}

// A small model of any fusion config (extended variants included), trained
// on `train_n` synthetic agents of seed `train_seed` and held out on
// `heldout_n` of `heldout_seed`, with the config's own feature builder.
inline FusionModel small_model_of(const FusionConfig& c, int train_n, int train_seed, int heldout_n,
                                  int heldout_seed) {
  const PredictorConfig p;
  const FeatureBuilder builder = make_feature_builder(p, c);
  auto data = [&](const char* name, int n, int seed) {
    const SyntheticSet set = make_synthetic_set(name, n, seed);
    std::vector<const Prediction*> predictions;
    for (const auto& b : set.baselines) predictions.push_back(&b);
    return build_fusion_dataset(builder, set.samples, most_probable_modes(predictions), c, name, &predictions);
  };
  FusionModel m = train_fusion(p, c, data("t", train_n, train_seed), data("h", heldout_n, heldout_seed));
  m.provenance = {{"note", "test"}};
  return m;
}

}  // namespace trajfuse::test
