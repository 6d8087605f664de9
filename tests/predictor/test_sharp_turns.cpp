// The sharp-turn candidates (docs/fusion.md "The sharp-turn candidates"):
// their rollout against the circle the unicycle's midpoint step traces, their
// place after the follow candidate, and checkpoint format 4.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "predictor/checkpoint.hpp"
#include "predictor/errors.hpp"
#include "predictor/features.hpp"
#include "predictor/fnv1a.hpp"
#include "predictor/fusion_config.hpp"
#include "predictor/fusion_training.hpp"
#include "tests/predictor/test_fusion_fixture.hpp"

namespace trajfuse {
namespace {

// build() of the straight cruising history with a C_0 `lateral` m to the left.
FusionInputs build_cruising(const FeatureBuilder& b, double lateral, std::vector<double>& phi) {
  Trajectory c0(6, 2);
  for (int t = 0; t < 6; ++t) c0.row(t) << 35.0 + 5.0 * (t + 1), lateral;
  phi.assign(static_cast<std::size_t>(b.layout().length()), 0.0);
  FusionInputs in;
  b.build(test::cruising_history(), c0, in, phi, nullptr);
  return in;
}

FusionConfig sharp_config(bool follow) {
  FusionConfig c;
  c.variant = FusionVariant::kExtended;
  c.extended.follow.enabled = follow;
  c.extended.sharp_turns.enabled = true;
  c.extended.sharp_turns.yaw_rate = 0.4;
  return c;
}

// With constant v and omega, the step x_{k+1} = x_k + v dt (cos, sin)(theta_k
// + omega dt / 2) is a chord of a circle: it subtends omega dt, its length is
// v dt, so the radius is v dt / (2 sin(omega dt / 2)), and the tangent at x_0
// is theta_0, putting the centre at x_0 + R (-sin theta_0, cos theta_0) for a
// left turn. Derived from the geometry, not from the rollout code.
void expect_on_circle(const Trajectory& traj, const UnicycleModel::State& x0, double omega, double dt) {
  const double v = x0[UnicycleModel::V], th = x0[UnicycleModel::THETA];
  const double r = v * dt / (2.0 * std::sin(std::abs(omega) * dt / 2.0));
  const double side = omega > 0 ? 1.0 : -1.0;
  const Point2 centre(x0[0] - side * r * std::sin(th), x0[1] + side * r * std::cos(th));
  for (int t = 0; t < traj.rows(); ++t) {
    const Point2 p(traj(t, 0), traj(t, 1));
    EXPECT_NEAR((p - centre).norm(), r, 1e-9) << "point " << t;
  }
  // Each step turns by omega dt: after T steps the chord to the last point
  // makes the angle omega T dt / 2 with the start heading.
  const Point2 last(traj(traj.rows() - 1, 0) - x0[0], traj(traj.rows() - 1, 1) - x0[1]);
  EXPECT_NEAR(std::atan2(last.y(), last.x()) - th, omega * static_cast<double>(traj.rows()) * dt / 2.0, 1e-9);
}

TEST(SharpTurns, FollowTheCircleOfTheirYawRateAndEndPhiAfterTheFollowCandidate) {
  const PredictorConfig p;
  const FusionConfig c = sharp_config(true);
  const FeatureBuilder b = make_feature_builder(p, c);
  EXPECT_EQ(b.layout().candidates(), 9);
  EXPECT_EQ(b.layout().extra_offset(0), 110);
  EXPECT_EQ(b.layout().extra_offset(1), 122);
  EXPECT_EQ(b.layout().extra_offset(2), 134);
  EXPECT_EQ(b.layout().length(), 146);
  std::vector<double> phi;
  const FusionInputs in = build_cruising(b, 0.2, phi);
  ASSERT_NEAR(in.ekf.omega_rep, 0.0, 1e-12);
  ASSERT_GT(in.ekf.state[UnicycleModel::V], 5.0);
  EXPECT_TRUE(in.world[6] == in.world[1]);  // the follow candidate, no leader: CV
  expect_on_circle(in.world[7], in.ekf.state, 0.4, p.dt);
  expect_on_circle(in.world[8], in.ekf.state, -0.4, p.dt);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 12; ++j) {
      EXPECT_EQ(phi[110 + 12 * i + j], in.local[6 + i].data()[j] - in.local[0].data()[j]) << i << " " << j;
    }
  }
  // Sharper than the paper's Left (0.18 rad/s): further left at the end.
  EXPECT_GT(in.world[7](5, 1), in.world[4](5, 1) + 1.0);
  EXPECT_LT(in.world[8](5, 1), in.world[5](5, 1) - 1.0);
}

TEST(SharpTurns, WithoutTheFollowCandidateTheyComeRightAfterTheEkfModes) {
  const PredictorConfig p;
  const FeatureBuilder b = make_feature_builder(p, sharp_config(false));
  EXPECT_EQ(b.layout().candidates(), 8);
  EXPECT_EQ(b.layout().length(), 134);
  std::vector<double> phi;
  const FusionInputs in = build_cruising(b, 0.0, phi);
  expect_on_circle(in.world[6], in.ekf.state, 0.4, p.dt);
  expect_on_circle(in.world[7], in.ekf.state, -0.4, p.dt);
}

TEST(SharpTurns, AYawRateAboveTheFloorIsKeptSoTheCandidateIsTheLeftMode) {
  // A history already turning left faster than 0.4 rad/s: max(omega_rep,
  // 0.4) = omega_rep, the paper's Left control, so the two agree bit for bit.
  std::vector<Point2> h;
  const double omega = 0.6, v = 8.0, dt = 0.5;
  for (int i = 0; i < 8; ++i) {
    const double th = omega * dt * i;
    h.emplace_back(v / omega * std::sin(th), v / omega * (1.0 - std::cos(th)));
  }
  const PredictorConfig p;
  const FeatureBuilder b = make_feature_builder(p, sharp_config(false));
  Trajectory c0(6, 2);
  c0.setZero();
  std::vector<double> phi(static_cast<std::size_t>(b.layout().length()));
  FusionInputs in;
  b.build(h, c0, in, phi, nullptr);
  ASSERT_GT(in.ekf.omega_rep, 0.4);
  EXPECT_TRUE(in.world[6] == in.world[4]);
  EXPECT_FALSE(in.world[7] == in.world[5]);  // Right floors at -0.18, the sharp right at -0.4
}

FusionModel small_sharp_model(bool follow) {
  FusionConfig c = test::small_fusion_config();
  c.variant = FusionVariant::kExtended;
  c.extended.follow.enabled = follow;
  c.extended.sharp_turns.enabled = true;
  return test::small_model_of(c, 200, 41, 60, 42);
}

std::string reseal(std::string body) { return body + ",\"checksum\":\"fnv1a64:" + fnv1a64_hex(body) + "\"}\n"; }

void expect_refused(const std::string& text, const std::string& key) {
  try {
    checkpoint_from_text(text, "m.json");
    FAIL() << "expected an InputError naming " << key;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("m.json"), std::string::npos) << e.what();
  }
}

TEST(SharpTurnsCheckpoint, IsFormatFourWithNineOutputsAndRoundTrips) {
  const FusionModel m = small_sharp_model(true);
  EXPECT_EQ(m.network.output_size(), 9);
  const std::string text = checkpoint_to_text(m);
  EXPECT_NE(text.find("\"format\":\"trajfuse.fusion-checkpoint/4\""), std::string::npos);
  EXPECT_NE(text.find("\"sharp_turns\":{\"enabled\":true,\"yaw_rate\":0.34999999999999998,\"accel\":0}"), std::string::npos);
  EXPECT_NE(text.find("{\"block\":\"follow_minus_baseline\",\"offset\":110,\"size\":12},"
                      "{\"block\":\"sharp_left_minus_baseline\",\"offset\":122,\"size\":12},"
                      "{\"block\":\"sharp_right_minus_baseline\",\"offset\":134,\"size\":12}"),
            std::string::npos);
  EXPECT_NE(text.find("\"candidates\":[\"baseline\",\"cv\",\"accel\",\"decel\",\"left\",\"right\",\"follow\","
                      "\"sharp_left\",\"sharp_right\"]"),
            std::string::npos);
  EXPECT_EQ(checkpoint_to_text(checkpoint_from_text(text, "m.json")), text);
  const std::string body = text.substr(0, text.rfind(",\"checksum\":\""));
  // Format 3 (follow only) with the sharp turns on, and format 4 with them off.
  std::string three = body;
  three.replace(three.find("fusion-checkpoint/4"), 19, "fusion-checkpoint/3");
  expect_refused(reseal(three), "extended.sharp_turns.enabled");
  std::string off = body;
  off.replace(off.find("\"sharp_turns\":{\"enabled\":true"), 29, "\"sharp_turns\":{\"enabled\":false");
  expect_refused(reseal(off), "extended.sharp_turns.enabled");
}

TEST(SharpTurnsCheckpoint, FormatFourWithoutTheFollowCandidateHasEightOutputs) {
  const FusionModel m = small_sharp_model(false);
  EXPECT_EQ(m.network.output_size(), 8);
  const std::string text = checkpoint_to_text(m);
  EXPECT_NE(text.find("\"format\":\"trajfuse.fusion-checkpoint/4\""), std::string::npos);
  EXPECT_NE(text.find("{\"block\":\"sharp_left_minus_baseline\",\"offset\":110,\"size\":12}"), std::string::npos);
  EXPECT_EQ(text.find("follow_minus_baseline"), std::string::npos);
  EXPECT_EQ(checkpoint_to_text(checkpoint_from_text(text, "m.json")), text);
}

TEST(SharpTurnsConfig, KeysAreHeldToPhysicalRanges) {
  for (const char* bad : {"yaw_rate: 0", "yaw_rate: 1.5", "yaw_rate: .nan", "accel: -11", "accel: 1e300",
                          "turn: 1"}) {
    const std::string text = std::string("variant: extended\nextended:\n  sharp_turns:\n    ") + bad + "\n";
    try {
      fusion_config_from_yaml(text, "s.yaml");
      FAIL() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("s.yaml:4"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("extended.sharp_turns."), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace trajfuse
