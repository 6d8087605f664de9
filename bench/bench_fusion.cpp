// Fusion benchmarks (docs/fusion.md): training throughput at the paper's scale
// (70,934 training samples, default config: 99 -> 128 -> 128 -> 6, batch 512,
// 2 threads) and inference per agent (EKF candidates + features + network) on
// one core, single-agent and batched. Synthetic data, see
// tests/predictor/test_fusion_synthetic.hpp.
#include <benchmark/benchmark.h>

#include <cmath>

#include "predictor/fusion_data.hpp"
#include "predictor/fusion_pipeline.hpp"
#include "predictor/fusion_training.hpp"
#include "tests/predictor/test_fusion_synthetic.hpp"

namespace {

using namespace trajfuse;

constexpr int kPaperTrainSamples = 70934;
constexpr int kHeldoutSamples = 9274;

FusionDataset dataset(const test::SyntheticSet& set, const FeatureBuilder& builder) {
  std::vector<const Trajectory*> baselines;
  for (const auto& p : set.baselines) baselines.push_back(&p.most_probable());
  return build_fusion_dataset(builder, set.samples, baselines, 1.0, "synthetic");
}

struct TrainingData {
  FusionDataset train, heldout;
};

const TrainingData& training_data() {
  static const TrainingData data = [] {
    const FeatureBuilder builder(PredictorConfig{}, FeatureFrame::kHeading);
    return TrainingData{dataset(test::make_synthetic_set("train", kPaperTrainSamples, 1), builder),
                        dataset(test::make_synthetic_set("heldout", kHeldoutSamples, 2), builder)};
  }();
  return data;
}

// Arg: epochs. Reports samples/s (sample passes through forward+backward).
void BM_TrainFusion(benchmark::State& state) {
  const TrainingData& data = training_data();
  FusionConfig config;  // the defaults of configs/fusion.yaml
  config.epochs = static_cast<int>(state.range(0));
  for (auto _ : state) {
    FusionModel model = train_fusion(PredictorConfig{}, config, data.train, data.heldout);
    benchmark::DoNotOptimize(model.training.heldout_ade);
  }
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(kPaperTrainSamples) * config.epochs, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TrainFusion)->Arg(1)->Arg(40)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

FusionModel inference_model() {
  const TrainingData& data = training_data();
  FusionModel model;
  model.stats = FeatureStats::compute(data.train.features, model.fusion.std_floor);
  model.network = DenseNetwork<double>({99, 128, 128, 6});
  model.network.initialize(7);
  return model;
}

void BM_FuseOneAgent(benchmark::State& state) {
  const test::SyntheticSet set = test::make_synthetic_set("bench", 256, 3);
  FusionPipeline pipeline(inference_model());
  FusionResult out;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % set.samples.size();
    pipeline.fuse(set.samples[k].history, set.baselines[k].most_probable(), out);
    benchmark::DoNotOptimize(out.weights);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FuseOneAgent);

// Arg: agents per call (e.g. everyone in a simulation tick).
void BM_FuseBatch(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const test::SyntheticSet set = test::make_synthetic_set("bench", static_cast<int>(n), 3);
  FusionPipeline pipeline(inference_model());
  std::vector<HistoryView> histories;
  std::vector<const Trajectory*> baselines;
  for (std::size_t i = 0; i < n; ++i) {
    histories.emplace_back(set.samples[i].history);
    baselines.push_back(&set.baselines[i].most_probable());
  }
  std::vector<FusionResult> out(n);
  for (auto _ : state) {
    pipeline.fuse_batch(histories, baselines, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_FuseBatch)->Arg(32)->Arg(256);

// The extended variant (docs/fusion.md "Variants"; the default of
// configs/fusion.yaml): 106 inputs (the leader block), the standstill gate,
// and one leader 20 m ahead of every agent, so the leader search runs.
// follow: with the follow candidate (a seventh output, the IDM rollout);
// sharp: with the two sharp-turn candidates after it (two more rollouts).
// modes: with three of the baseline's other modes (twelve outputs, 186 inputs).
FusionModel extended_inference_model(bool follow, bool sharp = false, bool modes = false) {
  FusionModel model;
  model.fusion.variant = FusionVariant::kExtended;
  model.fusion.extended.follow.enabled = follow;
  model.fusion.extended.sharp_turns.enabled = sharp;
  model.fusion.extended.baseline_modes.enabled = modes;
  const TrainingData& data = training_data();
  model.stats = FeatureStats::compute(data.train.features, model.fusion.std_floor);
  const int length = model.layout().length();
  model.stats.mean.resize(static_cast<std::size_t>(length), 0.0);
  model.stats.std.resize(static_cast<std::size_t>(length), 1.0);
  model.network = DenseNetwork<double>({length, 128, 128, model.layout().candidates()});
  model.network.initialize(7);
  return model;
}

std::vector<Neighbor> leader_ahead(const Sample& s) {
  const auto& h = s.history;
  const Point2 d = h.back() - h[h.size() - 2];
  const double heading = std::atan2(d.y(), d.x());
  Neighbor n;
  for (const Point2& p : h) n.history.push_back(p + 4.0 * d);  // four steps (12 to 28 m) ahead
  n.heading = heading;
  n.speed = d.norm() / 0.5;
  n.length = 4.5;
  return {n};
}

// Arg: agents per call.
void fuse_batch_extended(benchmark::State& state, bool follow, bool sharp = false, bool modes = false) {
  const auto n = static_cast<std::size_t>(state.range(0));
  test::SyntheticSet set = test::make_synthetic_set("bench", static_cast<int>(n), 3);
  FusionPipeline pipeline(extended_inference_model(follow, sharp, modes));
  // Five modes per agent, as context_net gives: the synthetic two and three
  // shifted sideways, the most probable first.
  for (auto& p : set.baselines) {
    for (int k = 1; k <= 3; ++k) {
      Trajectory m = p.modes[0];
      m.col(1).array() += 0.5 * k;
      p.modes.push_back(m);
    }
    p.probs = {0.4, 0.25, 0.15, 0.12, 0.08};
  }
  std::vector<HistoryView> histories;
  std::vector<const Trajectory*> baselines;
  std::vector<std::vector<Neighbor>> neighbours;
  std::vector<AgentContext> contexts;
  for (std::size_t i = 0; i < n; ++i) neighbours.push_back(leader_ahead(set.samples[i]));
  for (std::size_t i = 0; i < n; ++i) {
    histories.emplace_back(set.samples[i].history);
    baselines.push_back(&set.baselines[i].most_probable());
    contexts.push_back(AgentContext{4.5, neighbours[i], {}, set.baselines[i].modes, set.baselines[i].probs});
  }
  std::vector<FusionResult> out(n);
  for (auto _ : state) {
    pipeline.fuse_batch(histories, baselines, out, contexts);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
void BM_FuseBatchExtended(benchmark::State& state) { fuse_batch_extended(state, false); }
BENCHMARK(BM_FuseBatchExtended)->Arg(32)->Arg(256);
// The same with the follow candidate: every agent has a leader, so every
// agent runs the IDM rollout (30 Euler steps) and a second leader search.
void BM_FuseBatchFollow(benchmark::State& state) { fuse_batch_extended(state, true); }
BENCHMARK(BM_FuseBatchFollow)->Arg(32)->Arg(256);
// And with the sharp turns (nine outputs, 146 inputs).
void BM_FuseBatchFollowSharp(benchmark::State& state) { fuse_batch_extended(state, true, true); }
BENCHMARK(BM_FuseBatchFollowSharp)->Arg(32)->Arg(256);
// And with three of the baseline's five modes (configs/fusion.yaml's default:
// twelve outputs, 186 inputs).
void BM_FuseBatchFollowSharpModes(benchmark::State& state) { fuse_batch_extended(state, true, true, true); }
BENCHMARK(BM_FuseBatchFollowSharpModes)->Arg(32)->Arg(256);

// Training of the extended variant at the paper's scale (leader block of
// zeros-or-values from the synthetic set, no regime balance). Arg: epochs.
void BM_TrainFusionExtended(benchmark::State& state) {
  FusionConfig config;
  config.variant = FusionVariant::kExtended;
  config.epochs = static_cast<int>(state.range(0));
  const FeatureBuilder builder = make_feature_builder(PredictorConfig{}, config);
  static const TrainingData data{dataset(test::make_synthetic_set("train", kPaperTrainSamples, 1), builder),
                                 dataset(test::make_synthetic_set("heldout", kHeldoutSamples, 2), builder)};
  for (auto _ : state) {
    FusionModel model = train_fusion(PredictorConfig{}, config, data.train, data.heldout);
    benchmark::DoNotOptimize(model.training.heldout_ade);
  }
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(kPaperTrainSamples) * config.epochs, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TrainFusionExtended)->Arg(40)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// The EKF candidates alone, to split the per-agent cost.
void BM_CandidatesOneAgent(benchmark::State& state) {
  const test::SyntheticSet set = test::make_synthetic_set("bench", 256, 3);
  const CandidateGenerator generator{PredictorConfig{}};
  CandidateSet out;
  std::size_t i = 0;
  for (auto _ : state) {
    generator.generate(set.samples[i++ % set.samples.size()].history, out);
    benchmark::DoNotOptimize(out.mode_probs);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CandidatesOneAgent);

}  // namespace

BENCHMARK_MAIN();
