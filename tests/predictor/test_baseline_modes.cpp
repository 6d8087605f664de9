// The baseline's other modes as candidates (docs/fusion.md "The baseline's
// other modes"): which modes become candidates and in what order, their
// probabilities in phi, the padding of a baseline with fewer modes, K-mode
// fusion, and checkpoint format 5.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "predictor/checkpoint.hpp"
#include "predictor/errors.hpp"
#include "predictor/features.hpp"
#include "predictor/fnv1a.hpp"
#include "predictor/fusion_config.hpp"
#include "predictor/fusion_pipeline.hpp"
#include "tests/predictor/test_fusion_fixture.hpp"

namespace trajfuse {
namespace {

// A straight trajectory ahead of the cruising history ending at (35, 0),
// `step` m per point, `lateral` m to the left.
Trajectory ahead(double step, double lateral) {
  Trajectory t(6, 2);
  for (int i = 0; i < 6; ++i) t.row(i) << 35.0 + step * (i + 1), lateral;
  return t;
}

FusionConfig modes_config(int count, bool sharp = false) {
  FusionConfig c;
  c.variant = FusionVariant::kExtended;
  c.extended.sharp_turns.enabled = sharp;
  c.extended.baseline_modes.enabled = true;
  c.extended.baseline_modes.count = count;
  return c;
}

// phi for C_0 = `c0` with the context's modes.
std::vector<double> phi_of(const FeatureBuilder& b, const Trajectory& c0, const AgentContext& ctx, FusionInputs& in) {
  std::vector<double> phi(static_cast<std::size_t>(b.layout().length()), 0.0);
  b.build(test::cruising_history(), c0, in, phi, &ctx);
  return phi;
}

// Four modes, the most probable third, a tie between the first and the last.
struct FourModes {
  std::vector<Trajectory> modes = {ahead(5.0, 1.0), ahead(4.0, 0.0), ahead(5.0, 0.0), ahead(3.0, -1.0)};
  std::vector<double> probs = {0.2, 0.1, 0.5, 0.2};
  AgentContext context() const { return AgentContext{4.5, {}, {}, modes, probs}; }
};

TEST(BaselineModes, LayoutAddsTheProbabilitiesAfterTheMapAndTheModesLast) {
  const PredictorConfig p;
  const FeatureBuilder b = make_feature_builder(p, modes_config(3, true));
  // paper 99 + leader 7 + map 4 + probabilities 1 + 3, then sharp left and
  // right, then three modes, 12 numbers each.
  EXPECT_EQ(b.layout().context, 7 + 4 + 4);
  EXPECT_EQ(b.layout().candidates(), 6 + 2 + 3);
  EXPECT_EQ(b.layout().extra_offset(0), 99 + 15);
  EXPECT_EQ(b.layout().extra_offset(2), 99 + 15 + 24);
  EXPECT_EQ(b.layout().length(), 99 + 15 + 5 * 12);
  EXPECT_EQ(candidate_names(modes_config(3, true)),
            (std::vector<std::string>{"baseline", "cv", "accel", "decel", "left", "right", "sharp_left",
                                      "sharp_right", "baseline_mode_2", "baseline_mode_3", "baseline_mode_4"}));
}

TEST(BaselineModes, AlternativesAreTheOtherModesMostProbableFirstTiesByIndex) {
  const PredictorConfig p;
  const FeatureBuilder b = make_feature_builder(p, modes_config(3));
  const FourModes f;
  const AgentContext ctx = f.context();
  FusionInputs in;
  const std::vector<double> phi = phi_of(b, f.modes[2], ctx, in);
  // Ranked: mode 2 (0.5, C_0), mode 0 and mode 3 (0.2 each, mode 0 first), mode 1 (0.1).
  EXPECT_TRUE(in.world[6] == f.modes[0]);
  EXPECT_TRUE(in.world[7] == f.modes[3]);
  EXPECT_TRUE(in.world[8] == f.modes[1]);
  const int probs = 99 + 7 + 4;
  EXPECT_EQ(phi[probs + 0], 0.5);
  EXPECT_EQ(phi[probs + 1], 0.2);
  EXPECT_EQ(phi[probs + 2], 0.2);
  EXPECT_EQ(phi[probs + 3], 0.1);
  // C - C_0 in the heading frame (+x ahead): mode 0 is 1 m left of C_0 at every point.
  for (int t = 0; t < 6; ++t) {
    EXPECT_NEAR(phi[b.layout().extra_offset(0) + 2 * t], 0.0, 1e-12);
    EXPECT_NEAR(phi[b.layout().extra_offset(0) + 2 * t + 1], 1.0, 1e-12);
    // Mode 1 is 1 m per step slower: (t + 1) m behind.
    EXPECT_NEAR(phi[b.layout().extra_offset(2) + 2 * t], -(t + 1.0), 1e-12);
  }
}

TEST(BaselineModes, MissingModesAreCopiesOfTheBaselineAtProbabilityZero) {
  const PredictorConfig p;
  const FeatureBuilder b = make_feature_builder(p, modes_config(3));
  const int probs = 99 + 7 + 4;
  const std::vector<Trajectory> two = {ahead(5.0, 0.0), ahead(4.0, 0.0)};
  const std::vector<double> two_p = {0.7, 0.3};
  FusionInputs in;
  std::vector<double> phi = phi_of(b, two[0], AgentContext{4.5, {}, {}, two, two_p}, in);
  EXPECT_TRUE(in.world[6] == two[1]);
  EXPECT_TRUE(in.world[7] == two[0]);
  EXPECT_TRUE(in.world[8] == two[0]);
  EXPECT_EQ(phi[probs], 0.7);
  EXPECT_EQ(phi[probs + 1], 0.3);
  EXPECT_EQ(phi[probs + 2], 0.0);
  EXPECT_EQ(phi[probs + 3], 0.0);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(phi[b.layout().extra_offset(1) + j], 0.0);
  // No modes at all (a single-mode baseline, or no context): C_0 is all, p = 1.
  phi = phi_of(b, two[0], AgentContext{}, in);
  EXPECT_EQ(phi[probs], 1.0);
  for (int i = 1; i <= 3; ++i) EXPECT_EQ(phi[probs + i], 0.0);
  for (int k = 6; k < 9; ++k) EXPECT_TRUE(in.world[k] == two[0]);
}

TEST(BaselineModes, KModeFusionTakesTheOtherModesOfEachMode) {
  const PredictorConfig p;
  const FeatureBuilder b = make_feature_builder(p, modes_config(3));
  const FourModes f;
  const AgentContext ctx = f.context();
  FusionInputs in;
  // Mode 0 as C_0: its alternatives are modes 2 (0.5), 3 (0.2), 1 (0.1).
  const std::vector<double> phi = phi_of(b, f.modes[0], ctx, in);
  EXPECT_TRUE(in.world[6] == f.modes[2]);
  EXPECT_TRUE(in.world[7] == f.modes[3]);
  EXPECT_TRUE(in.world[8] == f.modes[1]);
  EXPECT_EQ(phi[99 + 7 + 4], 0.2);
  EXPECT_EQ(phi[99 + 7 + 4 + 1], 0.5);
}

TEST(BaselineModes, BadModesAreRefusedNamingTheMode) {
  const PredictorConfig p;
  const FeatureBuilder b = make_feature_builder(p, modes_config(2));
  FourModes f;
  f.modes[1] = Trajectory(5, 2);
  f.modes[1].setZero();
  FusionInputs in;
  try {
    phi_of(b, f.modes[2], f.context(), in);
    FAIL() << "a 5-point mode was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("baseline mode 1 has 5 points"), std::string::npos) << e.what();
  }
  f = FourModes{};
  f.modes[3](2, 1) = std::nan("");
  EXPECT_THROW(phi_of(b, f.modes[2], f.context(), in), InputError);
  f = FourModes{};
  f.probs.pop_back();
  EXPECT_THROW(phi_of(b, f.modes[2], f.context(), in), InputError);
}

TEST(BaselineModes, FusedIsTheConvexCombinationOfAllCandidatesAndFormat5RoundTrips) {
  const FusionConfig c = modes_config(2, true);
  FusionModel m = test::small_model_of(c, 200, 41, 60, 42);
  const std::string text = checkpoint_to_text(m);
  EXPECT_NE(text.find("\"format\":\"trajfuse.fusion-checkpoint/5\""), std::string::npos);
  const FusionModel back = checkpoint_from_text(text, "m.json");
  EXPECT_EQ(checkpoint_to_text(back), text);
  EXPECT_TRUE(back.fusion.baseline_modes());
  EXPECT_EQ(back.fusion.extended.baseline_modes.count, 2);

  FusionPipeline pipeline(back);
  // Two modes at 0.7 and 0.3 like the synthetic training set's (a feature
  // constant in training, such as a third mode's probability, is standardised
  // by the floor of its deviation and would swamp the network), the most
  // probable second.
  struct {
    std::vector<Trajectory> modes = {ahead(4.0, 0.5), ahead(5.0, 0.0)};
    std::vector<double> probs = {0.3, 0.7};
  } f;
  const AgentContext ctx{4.5, {}, {}, f.modes, f.probs};
  const FusionResult r = pipeline.fuse(test::cruising_history(), f.modes[1], &ctx);
  ASSERT_EQ(r.count, 10);
  double sum = 0.0;
  for (int k = 0; k < r.count; ++k) {
    EXPECT_GT(r.weights[k], 0.0);
    sum += r.weights[k];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // The last two candidates are mode 0 and a copy of C_0; fused is sum_k w_k C_k.
  const FusionInputs& in = pipeline.last_inputs();
  EXPECT_TRUE(in.world[8] == f.modes[0]);
  EXPECT_TRUE(in.world[9] == f.modes[1]);
  Trajectory expected = Trajectory::Zero(6, 2);
  for (int k = 0; k < r.count; ++k) expected += r.weights[k] * in.world[k];
  EXPECT_LT((expected - r.fused).cwiseAbs().maxCoeff(), 1e-12);
  // The batch path gives the same numbers.
  const std::vector<const Trajectory*> bs = {&f.modes[1]};
  const std::vector<AgentContext> cs = {ctx};
  std::vector<FusionResult> out(1);
  const std::vector<Point2> h = test::cruising_history();
  const std::vector<HistoryView> views = {h};
  pipeline.fuse_batch(views, bs, out, cs);
  for (int k = 0; k < r.count; ++k) EXPECT_NEAR(out[0].weights[k], r.weights[k], 1e-12);
}

// The checkpoint's body (without its checksum) sealed again, as an editor would.
std::string reseal(const std::string& text) {
  const std::string body = text.substr(0, text.rfind(",\"checksum\":\""));
  return body + ",\"checksum\":\"fnv1a64:" + fnv1a64_hex(body) + "\"}\n";
}

TEST(BaselineModes, CheckpointFormatsAndTheKeyMustAgree) {
  FusionModel m = test::small_model_of(modes_config(1), 120, 43, 40, 44);
  const std::string text = checkpoint_to_text(m);
  EXPECT_NO_THROW(checkpoint_from_text(reseal(text), "m.json"));  // the edit below is the only change
  // The key in format 4, or format 5 with the key off: refused naming the key.
  std::string four = text;
  four.replace(four.find("fusion-checkpoint/5"), 19, "fusion-checkpoint/4");
  std::string off = text;
  const std::string on = "\"baseline_modes\":{\"enabled\":true";
  ASSERT_NE(off.find(on), std::string::npos);
  off.replace(off.find(on), on.size(), "\"baseline_modes\":{\"enabled\":false");
  for (const std::string& bad : {four, off}) {
    try {
      checkpoint_from_text(reseal(bad), "m.json");
      FAIL() << "a format/key mismatch was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("config.fusion.extended.baseline_modes.enabled"), std::string::npos)
          << e.what();
    }
  }
}

TEST(BaselineModes, CountOutsideOneToSevenIsAConfigError) {
  for (const char* count : {"0", "8", "2.5"}) {
    const std::string yaml =
        std::string("variant: extended\nextended:\n  baseline_modes: {enabled: true, count: ") + count + "}\n";
    try {
      fusion_config_from_yaml(yaml, "f.yaml");
      FAIL() << "count " << count << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("extended.baseline_modes.count"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace trajfuse
