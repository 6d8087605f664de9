// The follow candidate (docs/fusion.md "The follow candidate"): the IDM
// rollout against numbers derived by hand, its place in the feature layout
// and the pipeline, and checkpoint format 3.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "predictor/checkpoint.hpp"
#include "predictor/errors.hpp"
#include "predictor/features.hpp"
#include "predictor/fnv1a.hpp"
#include "predictor/follow_candidate.hpp"
#include "predictor/fusion_config.hpp"
#include "predictor/fusion_pipeline.hpp"
#include "predictor/fusion_training.hpp"
#include "predictor/json_io.hpp"
#include "tests/predictor/test_fusion_fixture.hpp"

namespace trajfuse {
namespace {

UnicycleModel::State follow_state(double x, double y, double theta, double v) {
  UnicycleModel::State s;
  s << x, y, theta, v;
  return s;
}

TEST(FollowCandidate, OneSubstepByHand) {
  // v = v_lead = 10 m/s, gap 20 m, a 1.5, b 2, T 1.2, s0 2, one Euler step of 0.5 s:
  // s* = 2 + 10 * 1.2 + 0 = 14; acc = 1.5 (1 - 1 - (14/20)^2) = -0.735;
  // v' = 10 - 0.3675 = 9.6325; distance = (10 + 9.6325) / 2 * 0.5 = 4.908125.
  FollowCandidateConfig c;
  c.substeps = 1;
  Trajectory out;
  follow_candidate(c, follow_state(3.0, -1.0, 0.0, 10.0), FollowLeader{20.0, 10.0}, 0.5, 1, out);
  ASSERT_EQ(out.rows(), 1);
  EXPECT_NEAR(out(0, 0), 3.0 + 4.908125, 1e-12);
  EXPECT_NEAR(out(0, 1), -1.0, 1e-12);
  // Along the heading: the same distance at 90 degrees.
  follow_candidate(c, follow_state(3.0, -1.0, M_PI / 2, 10.0), FollowLeader{20.0, 10.0}, 0.5, 1, out);
  EXPECT_NEAR(out(0, 0), 3.0, 1e-12);
  EXPECT_NEAR(out(0, 1), -1.0 + 4.908125, 1e-12);
}

TEST(FollowCandidate, FarLeaderAtOurSpeedIsConstantVelocity) {
  // (s*/s)^2 ~ (14 / 1e6)^2 and v = v0: the acceleration is below 1e-9 m/s^2.
  Trajectory out;
  follow_candidate(FollowCandidateConfig{}, follow_state(0.0, 0.0, 0.0, 10.0), FollowLeader{1e6, 10.0}, 0.5, 6,
                   out);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(out(k, 0), 5.0 * (k + 1), 1e-8) << k;
}

TEST(FollowCandidate, StopsBehindAStandingLeaderWithoutPassingIt) {
  // 15 m/s towards a car standing 30 m ahead: s* = 2 + 18 + 225 / (2 sqrt 3)
  // = 84.95 m, so the IDM asks for -12 m/s^2, clipped to -9: at rest after
  // the IDM then eases off and closes up to the queue without reaching it.
  FollowCandidateConfig c;
  c.substeps = 1;
  Trajectory out;
  // One step of 0.5 s at the clipped -9 m/s^2: 15 -> 10.5 m/s, (15 + 10.5) / 2 * 0.5 m.
  follow_candidate(c, follow_state(0.0, 0.0, 0.0, 15.0), FollowLeader{30.0, 0.0}, 0.5, 1, out);
  EXPECT_NEAR(out(0, 0), 6.375, 1e-12);
  c.substeps = 5;
  follow_candidate(c, follow_state(0.0, 0.0, 0.0, 15.0), FollowLeader{30.0, 0.0}, 0.5, 6, out);
  EXPECT_LT(out(5, 0), 30.0);
  EXPECT_LT(out(5, 0) - out(4, 0), out(0, 0));  // slower at 3 s than in the first 0.5 s
  EXPECT_LT(out(5, 0), 45.0 - 0.5 * 2.0 * 9.0);  // harder braking than the Decel mode's -2 m/s^2
}

TEST(FollowCandidate, LeaderPullingAwayLetsAStandingCarStart) {
  // Standing, leader 3 m ahead leaving at 5 m/s: v0 = 5, the car starts.
  Trajectory out;
  follow_candidate(FollowCandidateConfig{}, follow_state(0.0, 0.0, 0.0, 0.0), FollowLeader{3.0, 5.0}, 0.5, 6, out);
  EXPECT_GT(out(5, 0), 0.5);
  EXPECT_LT(out(5, 0), 0.5 * 1.5 * 9.0 + 1e-9);  // at most the IDM's a for 3 s
}

// Own car along +x at 10 m/s (history every 5 m), now at (35, 0).

Neighbor follow_car(double x, double speed) {
  Neighbor n;
  for (int i = 0; i < 8; ++i) n.history.emplace_back(x - speed * 0.5 * (7 - i), 0.0);
  n.heading = 0.0;
  n.speed = speed;
  n.length = 4.0;
  return n;
}

TEST(FollowFeatures, CandidateEndsPhiAndIsTheCvCandidateWithoutALeader) {
  FusionConfig c;
  c.variant = FusionVariant::kExtended;
  c.extended.follow.enabled = true;
  const PredictorConfig p;
  const FeatureBuilder b = make_feature_builder(p, c);
  EXPECT_EQ(b.layout().candidates(), 7);
  EXPECT_EQ(b.layout().extra_offset(0), 99 + kLeaderContextSize + kMapContextSize);
  EXPECT_EQ(b.layout().length(), 110 + 12);
  const auto h = test::cruising_history();
  Trajectory c0(6, 2);
  for (int t = 0; t < 6; ++t) c0.row(t) << 35.0 + 5.0 * (t + 1), 0.3;
  std::vector<double> phi(static_cast<std::size_t>(b.layout().length()));
  FusionInputs in;
  b.build(h, c0, in, phi, nullptr);  // no context: no leader
  EXPECT_TRUE(in.world[6] == in.world[1]);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(phi[110 + j], in.local[6].data()[j] - in.local[0].data()[j]);
  // A standing car 25 m ahead (gap 21 m): the candidate brakes, C_6 falls behind CV.
  const std::vector<Neighbor> nbs = {follow_car(60.0, 0.0)};
  const AgentContext ctx{4.0, nbs, {}, {}, {}};
  b.build(h, c0, in, phi, &ctx);
  EXPECT_LT(in.world[6](5, 0), in.world[1](5, 0) - 5.0);
  EXPECT_LT(in.world[6](5, 0), 60.0 - 4.0);
  Trajectory alone;
  follow_candidate(c.extended.follow, in.ekf.state, FollowLeader{21.0, 0.0}, 0.5, 6, alone);
  EXPECT_TRUE(in.world[6] == alone);
}

FusionModel small_follow_model(double objective_guard = 1.0, std::optional<double> extended_guard = {}) {
  FusionConfig c = test::small_fusion_config();
  c.variant = FusionVariant::kExtended;
  c.extended.follow.enabled = true;
  c.objective.l_guard = objective_guard;
  c.extended.l_guard = extended_guard;
  return test::small_model_of(c, 300, 31, 100, 32);
}

TEST(FollowCheckpoint, IsFormatThreeWithSevenOutputsAndRoundTrips) {
  const FusionModel m = small_follow_model();
  EXPECT_EQ(m.network.output_size(), 7);
  const std::string text = checkpoint_to_text(m);
  EXPECT_NE(text.find("\"format\":\"trajfuse.fusion-checkpoint/3\""), std::string::npos);
  EXPECT_NE(text.find("\"block\":\"follow_minus_baseline\",\"offset\":110,\"size\":12"), std::string::npos);
  EXPECT_NE(text.find("\"candidates\":[\"baseline\",\"cv\",\"accel\",\"decel\",\"left\",\"right\",\"follow\"]"),
            std::string::npos);
  EXPECT_EQ(checkpoint_to_text(checkpoint_from_text(text, "m.json")), text);
  // Claiming format 2 with the follow candidate on is refused, naming the key.
  const std::string body = text.substr(0, text.rfind(",\"checksum\":\""));
  std::string two = body;
  two.replace(two.find("fusion-checkpoint/3"), 19, "fusion-checkpoint/2");
  two += ",\"checksum\":\"fnv1a64:" + fnv1a64_hex(two) + "\"}\n";
  try {
    checkpoint_from_text(two, "m.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("extended.follow.enabled"), std::string::npos) << e.what();
  }
}

TEST(ExtendedGuard, TrainsExactlyAsTheSameObjectiveGuardWeight) {
  // extended.objective.l_guard = 0.25 over objective.l_guard = 1 trains the
  // same network as objective.l_guard = 0.25, and another than l_guard = 1.
  const FusionModel over = small_follow_model(1.0, 0.25);
  const FusionModel direct = small_follow_model(0.25);
  const FusionModel paper_guard = small_follow_model(1.0);
  for (int t = 0; t < over.network.num_tensors(); ++t) {
    EXPECT_TRUE((over.network.tensor(t) == direct.network.tensor(t)).all()) << "tensor " << t;
  }
  bool differs = false;
  for (int t = 0; t < over.network.num_tensors(); ++t) {
    differs = differs || !(over.network.tensor(t) == paper_guard.network.tensor(t)).all();
  }
  EXPECT_TRUE(differs);
}

TEST(FollowConfig, ValuesOutsidePhysicalRangesNameTheKeyAndLine) {
  // 1e300 m/s^2 would overflow the rollout to infinite positions.
  for (const char* kv : {"accel: 1e300", "decel: 0", "max_decel: 25", "time_headway: 11", "min_gap: -1",
                         "min_desired_speed: 71", "substeps: 0"}) {
    const std::string text = std::string("variant: extended\nextended:\n  follow:\n    ") + kv + "\n";
    try {
      fusion_config_from_yaml(text, "f.yaml");
      FAIL() << kv;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("f.yaml:4"), std::string::npos) << what;
      EXPECT_NE(what.find("extended.follow."), std::string::npos) << what;
    }
  }
}

TEST(FollowCheckpoint, FormatTwoFilesAreUnchangedWhenTheFollowKeyIsOff) {
  FusionConfig c;
  c.variant = FusionVariant::kExtended;
  EXPECT_EQ(dump_json(fusion_config_to_json(c)).find("follow"), std::string::npos);
}

TEST(FollowPipeline, SevenWeightsSumToOneAndTheFusedPathIsTheirCombination) {
  FusionPipeline pipeline(small_follow_model());
  const auto h = test::cruising_history();
  Trajectory c0(6, 2);
  for (int t = 0; t < 6; ++t) c0.row(t) << 35.0 + 5.0 * (t + 1), 0.3;
  const std::vector<Neighbor> nbs = {follow_car(60.0, 0.0)};
  const AgentContext ctx{4.0, nbs, {}, {}, {}};
  // Without context (follow = CV): seven positive weights summing to 1.
  const FusionResult alone = pipeline.fuse(h, c0);
  EXPECT_EQ(alone.count, 7);
  double sum = 0.0;
  for (int k = 0; k < 7; ++k) {
    EXPECT_GT(alone.weights[k], 0.0);
    sum += alone.weights[k];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // With a standing leader (the synthetic training set has no neighbours, so
  // the leader features are far outside its statistics and the softmax may
  // saturate): still a convex combination of the seven world candidates.
  const FusionResult r = pipeline.fuse(h, c0, &ctx);
  sum = 0.0;
  for (int k = 0; k < 7; ++k) {
    EXPECT_GE(r.weights[k], 0.0);
    sum += r.weights[k];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  Trajectory expect = Trajectory::Zero(6, 2);
  for (int k = 0; k < 7; ++k) expect += r.weights[k] * pipeline.last_inputs().world[k];
  EXPECT_LT((expect - r.fused).cwiseAbs().maxCoeff(), 1e-12);
  // The batch form agrees.
  std::vector<HistoryView> hs = {h};
  std::vector<const Trajectory*> bs = {&c0};
  std::vector<FusionResult> out(1);
  const std::vector<AgentContext> ctxs = {ctx};
  pipeline.fuse_batch(hs, bs, out, ctxs);
  for (int k = 0; k < 7; ++k) EXPECT_NEAR(out[0].weights[k], r.weights[k], 1e-12);
}

}  // namespace
}  // namespace trajfuse
