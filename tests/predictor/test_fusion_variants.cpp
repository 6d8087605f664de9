// The extended fusion variant (docs/fusion.md "Variants"): the leader block
// and the standstill gate against hand-derived numbers, the config keys, the
// checkpoint format, and that the paper variant is untouched by it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "predictor/checkpoint.hpp"
#include "predictor/errors.hpp"
#include "predictor/features.hpp"
#include "predictor/fusion_config.hpp"
#include "predictor/fusion_pipeline.hpp"
#include "predictor/fusion_training.hpp"
#include "predictor/json_io.hpp"
#include "tests/predictor/test_fusion_fixture.hpp"

namespace trajfuse {
namespace {

// Own car: test::cruising_history(), length 4.
std::vector<Point2> cruising() { return test::cruising_history(); }

Neighbor car(std::vector<Point2> history, double heading, double speed, double length) {
  Neighbor n;
  n.history = std::move(history);
  n.heading = heading;
  n.speed = speed;
  n.length = length;
  return n;
}

std::array<double, kLeaderContextSize> leader(const std::vector<Neighbor>& nbs, double own_length = 4.0) {
  std::array<double, kLeaderContextSize> out{};
  const AgentContext ctx{own_length, nbs, {}, {}, {}};
  leader_features(LeaderContextConfig{}, Point2(35.0, 0.0), 0.0, 10.0, 0.5, &ctx, out);
  return out;
}

TEST(LeaderFeatures, GapClosingRequiredDecelerationAndLeaderAccelerationByHand) {
  // Leader 25 m ahead, 0.5 m left, length 5, 6 m/s; its last steps 3, 3, 2.5 m
  // (6, 6, 5 m/s): acceleration (5 - 6) / (2 * 0.5) = -1 m/s^2.
  const auto f = leader({car({{51.5, 0.5}, {54.5, 0.5}, {57.5, 0.5}, {60.0, 0.5}}, 0.0, 6.0, 5.0)});
  EXPECT_EQ(f[0], 1.0);
  EXPECT_DOUBLE_EQ(f[1], 25.0 - 4.5);            // centre distance minus half lengths
  EXPECT_DOUBLE_EQ(f[2], 6.0);                   // its speed along our heading
  EXPECT_DOUBLE_EQ(f[3], 4.0);                   // 10 - 6
  EXPECT_DOUBLE_EQ(f[4], 16.0 / (2.0 * 20.5));   // closing^2 / (2 gap)
  EXPECT_DOUBLE_EQ(f[5], -1.0);
  EXPECT_EQ(f[6], 1.0);
}

TEST(LeaderFeatures, NearestInLaneCarAheadIsTheLeader) {
  const auto f = leader({car({{75.0, 0.0}}, 0.0, 10.0, 4.0),   // 40 m ahead
                         car({{45.0, 3.5}}, 0.0, 10.0, 4.0),   // next lane
                         car({{25.0, 0.0}}, 0.0, 10.0, 4.0),   // behind
                         car({{40.0, 0.0}}, kPi, 10.0, 4.0),   // oncoming
                         car({{55.0, -1.0}}, 0.3, 12.0, 4.0)}); // 20 m ahead: the leader
  EXPECT_EQ(f[0], 1.0);
  EXPECT_DOUBLE_EQ(f[1], 20.0 - 4.0);
  EXPECT_DOUBLE_EQ(f[2], 12.0 * std::cos(0.3));
  EXPECT_DOUBLE_EQ(f[3], 10.0 - 12.0 * std::cos(0.3));
  EXPECT_EQ(f[4], 0.0);  // opening: no braking needed
  EXPECT_EQ(f[6], 0.0);  // one history point: acceleration unknown
  EXPECT_EQ(f[5], 0.0);
}

TEST(LeaderFeatures, AbsentLeaderIsFlagZeroNotAZeroGap) {
  for (const auto& f : {leader({}), leader({car({{45.0, 3.5}}, 0.0, 1.0, 4.0)}),
                        leader({car({{90.0, 0.0}}, 0.0, 1.0, 4.0)})}) {  // beyond 50 m
    for (double x : f) EXPECT_EQ(x, 0.0);
  }
  std::array<double, kLeaderContextSize> out{};
  out.fill(7.0);
  leader_features(LeaderContextConfig{}, Point2(0, 0), 0.0, 10.0, 0.5, nullptr, out);
  for (double x : out) EXPECT_EQ(x, 0.0);
}

TEST(LeaderFeatures, RequiredDecelerationIsClippedAndTheGapFloored) {
  // 1 m centre distance, lengths 0: gap 1 m floored to... 1 (above min_gap 0.5);
  // closing 10 m/s -> 100 / 2 = 50, clipped to 10.
  const auto f = leader({car({{36.0, 0.0}}, 0.0, 0.0, 0.0)}, 0.0);
  EXPECT_DOUBLE_EQ(f[1], 1.0);
  EXPECT_EQ(f[4], 10.0);
}

LaneCenterline lane(std::vector<Point2> points) {
  LaneCenterline l;
  l.lane = "l";
  l.points = std::move(points);
  return l;
}

std::array<double, kMapContextSize> map_of(const std::vector<LaneCenterline>& lanes) {
  std::array<double, kMapContextSize> out{};
  const AgentContext ctx{4.0, {}, lanes, {}, {}};
  map_features(MapContextConfig{}, Point2(35.0, 0.0), 0.0, &ctx, out);
  return out;
}

TEST(MapFeatures, OwnLaneEndAndHeadingAheadByHand) {
  // Own lane 0.5 m to the left, from x = 31 to 61: 26 m left from x = 35,
  // short of 50 - 2: it ends ahead; straight, so no heading change.
  const auto f = map_of({lane({{31.0, 0.5}, {41.0, 0.5}, {61.0, 0.5}}),
                         lane({{61.0, 0.1}, {31.0, 0.1}}),     // oncoming, nearer: not ours
                         lane({{31.0, 3.5}, {61.0, 3.5}})});   // next lane
  EXPECT_EQ(f[0], 1.0);
  EXPECT_EQ(f[1], 1.0);
  EXPECT_DOUBLE_EQ(f[2], 26.0);
  EXPECT_EQ(f[3], 0.0);
  // A bend: 10 m straight, then 45 degrees; 20 m ahead lies on the second
  // segment (10 + 14.14 >= 20): heading change pi/4; 24.14 m to the end.
  const auto g = map_of({lane({{35.0, 0.0}, {45.0, 0.0}, {55.0, 10.0}})});
  EXPECT_DOUBLE_EQ(g[2], 10.0 + std::sqrt(200.0));
  EXPECT_NEAR(g[3], kPi / 4, 1e-15);
  // A lane running on past the map's reach (50 m) does not end ahead.
  const auto h = map_of({lane({{30.0, 0.0}, {86.0, 0.0}})});
  EXPECT_EQ(h[0], 1.0);
  EXPECT_EQ(h[1], 0.0);
  EXPECT_EQ(h[2], 0.0);
}

TEST(MapFeatures, NoLaneNearIsAllZero) {
  for (const auto& f : {map_of({}), map_of({lane({{31.0, 3.5}, {61.0, 3.5}})})}) {
    for (double x : f) EXPECT_EQ(x, 0.0);
  }
}

TEST(StandstillGate, LastStepsSlowerThanTheThreshold) {
  StandstillGateConfig gate;  // 0.5 m/s over 2 steps of 0.5 s: each step < 0.25 m
  std::vector<Point2> h(8, Point2(3.0, 4.0));
  EXPECT_TRUE(is_standing(h, gate, 0.5));
  h[7] = Point2(3.0, 4.24);
  EXPECT_TRUE(is_standing(h, gate, 0.5));
  h[7] = Point2(3.0, 4.25);  // exactly 0.5 m/s: not below
  EXPECT_FALSE(is_standing(h, gate, 0.5));
  h[7] = h[6];
  h[4] = Point2(0.0, 0.0);  // q_4 -> q_5 is three steps back: outside the 2-step window
  EXPECT_TRUE(is_standing(h, gate, 0.5));
  gate.steps = 3;
  EXPECT_FALSE(is_standing(h, gate, 0.5));
  EXPECT_FALSE(is_standing(cruising(), StandstillGateConfig{}, 0.5));
}

TEST(FusionVariantConfig, PaperIsTheBuiltInDefaultAndWritesNoVariantKeys) {
  const FusionConfig c;
  EXPECT_TRUE(c.is_paper());
  const auto j = fusion_config_to_json(c);
  EXPECT_FALSE(j.contains("variant"));
  EXPECT_FALSE(j.contains("extended"));
  EXPECT_FALSE(c.standstill_gate());
  EXPECT_FALSE(c.leader_context());
  EXPECT_EQ(c.regime_balance(), 0.0);
}

TEST(FusionVariantConfig, ExtendedRoundTripsAndUnknownKeysNameThePath) {
  const FusionConfig c = fusion_config_from_yaml(
      "variant: extended\nextended:\n  regime_balance: 0.25\n  leader:\n    range: 40\n", "f.yaml");
  EXPECT_FALSE(c.is_paper());
  EXPECT_EQ(c.regime_balance(), 0.25);
  EXPECT_EQ(c.extended.leader.range, 40.0);
  const std::string text = dump_json(fusion_config_to_json(c));
  EXPECT_EQ(dump_json(fusion_config_to_json(fusion_config_from_yaml(text, "x"))), text);
  try {
    fusion_config_from_yaml("variant: extended\nextended:\n  standstill_gate:\n    sped: 1\n", "f.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "f.yaml:4: unknown key 'extended.standstill_gate.sped'");
  }
  EXPECT_THROW(fusion_config_from_yaml("variant: sparsemax\n", "f"), InputError);
  EXPECT_THROW(fusion_config_from_yaml("extended:\n  regime_balance: 2\n", "f"), InputError);
}

TEST(RegimeWeights, InverseFrequencyToThePowerOfTheBalanceWithMeanOne) {
  FusionDataset d;
  d.targets.resize(12, 4);
  d.regime = {0, 0, 0, 2};  // three cv, one decel
  d.gated = {0, 0, 0, 0};
  // balance 1: N / (R n_r) = 4 / (2 * 3) and 4 / (2 * 1) -> 2/3, 2 (mean 1 already).
  const auto w = regime_weights(d, 1.0);
  EXPECT_NEAR(w[0], 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(w[3], 2.0, 1e-15);
  // balance 0.5: sqrt(2/3), sqrt(2), scaled to mean 1.
  const auto h = regime_weights(d, 0.5);
  const double a = std::sqrt(2.0 / 3.0), b = std::sqrt(2.0), k = 4.0 / (3 * a + b);
  EXPECT_NEAR(h[0], a * k, 1e-15);
  EXPECT_NEAR(h[3], b * k, 1e-15);
  EXPECT_TRUE(regime_weights(d, 0.0).empty());
  d.regime[1] = -1;
  EXPECT_THROW(regime_weights(d, 0.5), InputError);
}

FusionModel small_extended_model() {
  FusionConfig c = test::small_fusion_config();
  c.variant = FusionVariant::kExtended;
  return test::small_model_of(c, 300, 21, 100, 22);
}

TEST(ExtendedCheckpoint, IsFormatTwoWithTheLeaderBlockAndRoundTrips) {
  const FusionModel m = small_extended_model();
  const std::string text = checkpoint_to_text(m);
  EXPECT_NE(text.find("\"format\":\"trajfuse.fusion-checkpoint/2\""), std::string::npos);
  EXPECT_NE(text.find("\"block\":\"leader_context\",\"offset\":99,\"size\":7"), std::string::npos);
  EXPECT_EQ(checkpoint_to_text(checkpoint_from_text(text, "m.json")), text);
}

TEST(ExtendedCheckpoint, PaperCheckpointIsFormatOneWithoutVariantKeys) {
  const std::string text = checkpoint_to_text(test::small_trained_model());
  EXPECT_NE(text.find("\"format\":\"trajfuse.fusion-checkpoint/1\""), std::string::npos);
  EXPECT_EQ(text.find("variant"), std::string::npos);
  EXPECT_EQ(text.find("leader"), std::string::npos);
}

TEST(ExtendedCheckpoint, FormatAndVariantMustAgree) {
  // A format-1 document that claims the extended variant (re-sealed, so only
  // the consistency check can catch it) is an error, and vice versa.
  std::string one = checkpoint_to_text(test::small_trained_model());
  const std::string cut = one.substr(0, one.rfind(",\"checksum\":\""));
  auto reseal = [](const std::string& body) {
    return body + ",\"checksum\":\"fnv1a64:" + fnv1a64_hex(body) + "\"}\n";
  };
  std::string bad = cut;
  bad.replace(bad.find("\"fusion\":{") + 10, 0, "\"variant\":\"extended\",");
  EXPECT_THROW(checkpoint_from_text(reseal(bad), "m.json"), InputError);
  std::string two = cut;
  two.replace(two.find("fusion-checkpoint/1"), 19, "fusion-checkpoint/2");
  EXPECT_THROW(checkpoint_from_text(reseal(two), "m.json"), InputError);
  std::string three = cut;
  three.replace(three.find("fusion-checkpoint/1"), 19, "fusion-checkpoint/9");
  try {
    checkpoint_from_text(reseal(three), "m.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'trajfuse.fusion-checkpoint/9', this build reads"), std::string::npos);
  }
}

// extended.standstill_gate.train_on_gated (docs/fusion.md "Robustness"):
// off by default and absent from checkpoints unless set, so older format-2
// files read as before.
TEST(TrainOnGated, DefaultsFalseAndIsWrittenOnlyWhenTrue) {
  const FusionConfig off = fusion_config_from_yaml("variant: extended\n", "f.yaml");
  EXPECT_FALSE(off.extended.standstill_gate.train_on_gated);
  EXPECT_EQ(dump_json(fusion_config_to_json(off)).find("train_on_gated"), std::string::npos);
  const FusionConfig on = fusion_config_from_yaml(
      "variant: extended\nextended:\n  standstill_gate:\n    train_on_gated: true\n", "f.yaml");
  EXPECT_TRUE(on.extended.standstill_gate.train_on_gated);
  const std::string text = dump_json(fusion_config_to_json(on));
  EXPECT_NE(text.find("\"steps\":1,\"train_on_gated\":true}"), std::string::npos);
  EXPECT_TRUE(fusion_config_from_yaml(text, "x").extended.standstill_gate.train_on_gated);
  const std::string bad = "variant: extended\nextended:\n  standstill_gate:\n    train_on_gated: 2\n";
  EXPECT_THROW(fusion_config_from_yaml(bad, "f"), InputError);
}

TEST(TrainOnGated, RegimeWeightsCountTheGatedSamples) {
  FusionDataset d;
  d.targets.resize(12, 4);
  d.regime = {0, 0, 0, 2};
  d.gated = {0, 0, 0, 1};
  // Gated left out: three cv in one regime, weight 1 each, the gated one 0.
  const auto out = regime_weights(d, 1.0);
  EXPECT_NEAR(out[0], 1.0, 1e-15);
  EXPECT_EQ(out[3], 0.0);
  // Gated counted: 4 / (2 * 3) and 4 / (2 * 1), as if nothing were gated.
  const auto in = regime_weights(d, 1.0, true);
  EXPECT_NEAR(in[0], 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(in[3], 2.0, 1e-15);
}

// With only the gate on (no context blocks) the features are the paper's, so
// training on the gated samples is the paper's training: same permutation,
// same network, same epoch losses. Leaving them out (the default) differs.
TEST(TrainOnGated, GateOnlyModelTrainsExactlyLikeThePaper) {
  FusionConfig paper = test::small_fusion_config();
  paper.epochs = 2;
  FusionConfig gate = paper;
  gate.variant = FusionVariant::kExtended;
  gate.extended.leader.enabled = false;
  gate.extended.map.enabled = false;
  const PredictorConfig p;
  const FeatureBuilder builder = make_feature_builder(p, gate);
  auto data = [&](const char* name, int n, int seed) {
    test::SyntheticSet set = test::make_synthetic_set(name, n, seed);
    std::vector<const Trajectory*> baselines;
    for (const auto& b : set.baselines) baselines.push_back(&b.most_probable());
    return build_fusion_dataset(builder, set.samples, baselines, gate, name);
  };
  FusionDataset train = data("t", 300, 21), held = data("h", 100, 22);
  FusionDataset paper_train = train, paper_held = held;
  paper_train.gated.clear();
  paper_held.gated.clear();
  // Mark every fourth sample standing (the synthetic cars all move).
  train.gated.assign(static_cast<std::size_t>(train.size()), 0);
  for (std::size_t i = 0; i < train.gated.size(); i += 4) train.gated[i] = 1;
  held.gated.assign(static_cast<std::size_t>(held.size()), 0);
  const FusionModel ref = train_fusion(p, paper, paper_train, paper_held);
  gate.extended.standstill_gate.train_on_gated = true;
  const FusionModel on = train_fusion(p, gate, train, held);
  gate.extended.standstill_gate.train_on_gated = false;
  const FusionModel off = train_fusion(p, gate, train, held);
  ASSERT_EQ(on.training.history.size(), 2u);
  for (std::size_t e = 0; e < 2; ++e) {
    EXPECT_EQ(on.training.history[e].loss, ref.training.history[e].loss);
    EXPECT_NE(off.training.history[e].loss, ref.training.history[e].loss);
  }
  ASSERT_EQ(on.network.num_tensors(), ref.network.num_tensors());
  for (int t = 0; t < ref.network.num_tensors(); ++t) {
    EXPECT_TRUE((on.network.tensor(t) == ref.network.tensor(t)).all()) << "tensor " << t;
  }
  EXPECT_FALSE((off.network.tensor(0) == ref.network.tensor(0)).all());
}

TEST(ExtendedPipeline, StandingAgentGetsExactlyTheBaseline) {
  FusionPipeline pipeline(small_extended_model());
  std::vector<Point2> h(8, Point2(10.0, -2.0));
  for (int i = 0; i < 8; ++i) h[i].x() += 0.01 * i;
  Trajectory c0(6, 2);
  for (int t = 0; t < 6; ++t) c0.row(t) << 10.1 + 0.01 * t, -2.0;
  const FusionResult r = pipeline.fuse(h, c0);
  EXPECT_EQ(r.weights[0], 1.0);
  for (int k = 1; k < kNumFusionCandidates; ++k) EXPECT_EQ(r.weights[k], 0.0);
  EXPECT_TRUE(r.fused == c0);
  // The batch form gates the same.
  std::vector<HistoryView> hs = {h};
  std::vector<const Trajectory*> bs = {&c0};
  std::vector<FusionResult> out(1);
  pipeline.fuse_batch(hs, bs, out);
  EXPECT_TRUE(out[0].fused == c0);
}

}  // namespace
}  // namespace trajfuse
