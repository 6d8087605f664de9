// Fusion features (method.md section 6): layout, frames, every block against
// its definition, standardisation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "predictor/errors.hpp"
#include "predictor/features.hpp"

namespace trajfuse {
namespace {

constexpr double kHeading = kPi / 6;  // 30 degrees
constexpr double kStep = 5.0;         // m per 0.5 s: 10 m/s

Point2 along(double forward, double left) {
  return {forward * std::cos(kHeading) - left * std::sin(kHeading),
          forward * std::sin(kHeading) + left * std::cos(kHeading)};
}

// q_0..q_7 on a straight line at 30 degrees, 10 m/s, ending at (20, -3).
std::vector<Point2> straight_history(int n = 8) {
  std::vector<Point2> h;
  for (int i = 0; i < n; ++i) h.push_back(Point2(20.0, -3.0) + along(kStep * (i - (n - 1)), 0.0));
  return h;
}

// A baseline 4.9 m per step ahead and 1 m to the left of the heading.
Trajectory baseline_left_of_heading(int horizon = 6) {
  Trajectory t(horizon, 2);
  for (int i = 0; i < horizon; ++i) t.row(i) = (Point2(20.0, -3.0) + along(4.9 * (i + 1), 1.0)).transpose();
  return t;
}

struct Built {
  FusionInputs inputs;
  std::vector<double> phi;
};

Built build(FeatureFrame frame, const PredictorConfig& config = {}) {
  FeatureBuilder builder(config, frame);
  Built b;
  b.phi.assign(builder.layout().length(), -999.0);
  builder.build(straight_history(config.history), baseline_left_of_heading(config.horizon), b.inputs, b.phi);
  return b;
}

TEST(FeatureLayout, DefaultsGiveTheNinetyNineNumbersOfSectionSix) {
  const FeatureLayout l{6, 5};
  EXPECT_EQ(l.length(), 99);
  EXPECT_EQ(l.baseline_offset(), 0);
  EXPECT_EQ(l.delta_offset(1), 12);
  EXPECT_EQ(l.delta_offset(5), 60);
  EXPECT_EQ(l.mean_delta_offset(), 72);
  EXPECT_EQ(l.probs_offset(), 84);
  EXPECT_EQ(l.onehot_offset(), 89);
  EXPECT_EQ(l.summary_offset(), 94);
}

TEST(FeatureLayout, LengthIsTwoTTimesModesPlusTwoPlusTwoModesPlusFive) {
  EXPECT_EQ((FeatureLayout{4, 5}.length()), 2 * 4 * 7 + 10 + 5);
  EXPECT_EQ((FeatureLayout{12, 3}.length()), 2 * 12 * 5 + 6 + 5);
}

TEST(FeatureBuilder, HeadingFrameBaselineBlockIsForwardAndLateralOffsets) {
  const Built b = build(FeatureFrame::kHeading);
  for (int t = 0; t < 6; ++t) {
    EXPECT_NEAR(b.phi[2 * t], 4.9 * (t + 1), 1e-9);
    EXPECT_NEAR(b.phi[2 * t + 1], 1.0, 1e-9);
  }
}

TEST(FeatureBuilder, TranslateFrameKeepsWorldAxesWithOriginAtNow) {
  const Built b = build(FeatureFrame::kTranslate);
  for (int t = 0; t < 6; ++t) {
    const Point2 expected = along(4.9 * (t + 1), 1.0);
    EXPECT_NEAR(b.phi[2 * t], expected.x(), 1e-9);
    EXPECT_NEAR(b.phi[2 * t + 1], expected.y(), 1e-9);
  }
}

TEST(FeatureBuilder, CandidateDeltasFollowConstantControlsAlongTheHeading) {
  // A noiseless straight line: x_hat = (q_7, 30 deg, 10 m/s), a_rep = omega_rep = 0.
  // Along the heading, constant acceleration a gives s(t) = 10 t + a t^2 / 2
  // (midpoint integration is exact for it): Accel a = 1.5, Decel a = -2.
  const Built b = build(FeatureFrame::kHeading);
  const FeatureLayout l{6, 5};
  for (int t = 1; t <= 6; ++t) {
    const double time = 0.5 * t;
    const double c0x = 4.9 * t, c0y = 1.0;
    const int j = 2 * (t - 1);
    EXPECT_NEAR(b.phi[l.delta_offset(1) + j], 10 * time - c0x, 1e-9) << "cv t=" << t;
    EXPECT_NEAR(b.phi[l.delta_offset(1) + j + 1], -c0y, 1e-9);
    EXPECT_NEAR(b.phi[l.delta_offset(2) + j], 10 * time + 0.75 * time * time - c0x, 1e-9) << "accel";
    EXPECT_NEAR(b.phi[l.delta_offset(3) + j], 10 * time - 1.0 * time * time - c0x, 1e-9) << "decel";
  }
  // Left/Right: turning at +-0.18 rad/s at 10 m/s, each step a chord of 5 m
  // at the mid-step heading; mirror images of each other.
  double x = 0, y = 0, th = 0;
  for (int t = 1; t <= 6; ++t) {
    x += kStep * std::cos(th + 0.18 * 0.25);
    y += kStep * std::sin(th + 0.18 * 0.25);
    th += 0.18 * 0.5;
    const int j = 2 * (t - 1);
    EXPECT_NEAR(b.phi[l.delta_offset(4) + j], x - 4.9 * t, 1e-9) << "left t=" << t;
    EXPECT_NEAR(b.phi[l.delta_offset(4) + j + 1], y - 1.0, 1e-9);
    EXPECT_NEAR(b.phi[l.delta_offset(5) + j], x - 4.9 * t, 1e-9) << "right t=" << t;
    EXPECT_NEAR(b.phi[l.delta_offset(5) + j + 1], -y - 1.0, 1e-9);
  }
}

TEST(FeatureBuilder, ProbabilityBlocksFollowTheModeScores) {
  // a_rep = omega_rep = 0: scores CV 1.2, Accel = Decel = -0.5/0.9, Left = Right = -0.05/0.08.
  const Built b = build(FeatureFrame::kHeading);
  const FeatureLayout l{6, 5};
  const double e_cv = std::exp(1.2), e_long = std::exp(-0.5 / 0.9), e_turn = std::exp(-0.05 / 0.08);
  const double z = e_cv + 2 * e_long + 2 * e_turn;
  const double expected[5] = {e_cv / z, e_long / z, e_long / z, e_turn / z, e_turn / z};
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(b.phi[l.probs_offset() + k], expected[k], 1e-12);
    EXPECT_EQ(b.phi[l.onehot_offset() + k], k == 0 ? 1.0 : 0.0);  // CV is the most probable
  }
}

TEST(FeatureBuilder, WeightedMeanBlockIsPiWeightedCandidatesMinusBaseline) {
  const Built b = build(FeatureFrame::kHeading);
  const FeatureLayout l{6, 5};
  for (int j = 0; j < 12; ++j) {
    double bar = 0;
    for (int k = 1; k <= 5; ++k) bar += b.phi[l.probs_offset() + k - 1] * (b.phi[l.delta_offset(k) + j] + b.phi[j]);
    EXPECT_NEAR(b.phi[l.mean_delta_offset() + j], bar - b.phi[j], 1e-9);
  }
}

TEST(FeatureBuilder, MotionSummaryBlockIsSpeedControlsAndUncertainties) {
  const Built b = build(FeatureFrame::kHeading);
  const FeatureLayout l{6, 5};
  const auto& P = b.inputs.ekf.covariance;
  EXPECT_NEAR(b.phi[l.summary_offset() + 0], 10.0, 1e-9);
  EXPECT_NEAR(b.phi[l.summary_offset() + 1], 0.0, 1e-12);
  EXPECT_NEAR(b.phi[l.summary_offset() + 2], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(b.phi[l.summary_offset() + 3], std::sqrt(P(0, 0) + P(1, 1)));
  EXPECT_DOUBLE_EQ(b.phi[l.summary_offset() + 4], std::sqrt(P(3, 3)));
}

TEST(FeatureBuilder, EveryEntryIsWritten) {
  const Built b = build(FeatureFrame::kHeading);
  for (double v : b.phi) EXPECT_NE(v, -999.0);
}

TEST(FeatureBuilder, GeneralInHistoryLengthAndHorizon) {
  PredictorConfig c;
  c.history = 5;
  c.horizon = 4;
  const Built b = build(FeatureFrame::kHeading, c);
  ASSERT_EQ(b.phi.size(), 71u);
  EXPECT_NEAR(b.phi[2 * 3], 4.9 * 4, 1e-9);                     // last baseline point
  EXPECT_NEAR(b.phi[8 + 6], 10 * 2.0 - 4.9 * 4, 1e-9);           // CV minus baseline, t = 4
}

TEST(FeatureBuilder, RejectsBaselineOfWrongLength) {
  FeatureBuilder builder(PredictorConfig{}, FeatureFrame::kHeading);
  FusionInputs in;
  std::vector<double> phi(99);
  EXPECT_THROW(builder.build(straight_history(), baseline_left_of_heading(5), in, phi), InputError);
  EXPECT_THROW(builder.build(straight_history(7), baseline_left_of_heading(), in, phi), InputError);
}

TEST(FrameTransform, ToWorldInvertsToLocal) {
  const FrameTransform f = make_feature_frame(FeatureFrame::kHeading, Point2(3, 4), 2.0);
  const Point2 p(-7.5, 12.25);
  EXPECT_NEAR((f.to_world(f.to_local(p)) - p).norm(), 0.0, 1e-12);
  EXPECT_NEAR(f.to_local(p).norm(), (p - Point2(3, 4)).norm(), 1e-12);  // a rigid motion
}

TEST(FeatureFrameName, RoundTripsAndRejectsUnknown) {
  EXPECT_EQ(feature_frame_from_name(feature_frame_name(FeatureFrame::kTranslate)), FeatureFrame::kTranslate);
  EXPECT_THROW(feature_frame_from_name("ego"), InputError);
}

TEST(FeatureStats, PopulationMeanAndStdWithFloorOnConstantEntries) {
  Eigen::MatrixXd x(2, 4);
  x << 1, 2, 3, 6,
       5, 5, 5, 5;
  const FeatureStats s = FeatureStats::compute(x, 1e-6);
  EXPECT_DOUBLE_EQ(s.mean[0], 3.0);
  EXPECT_DOUBLE_EQ(s.std[0], std::sqrt((4.0 + 1.0 + 0.0 + 9.0) / 4.0));
  EXPECT_DOUBLE_EQ(s.mean[1], 5.0);
  EXPECT_DOUBLE_EQ(s.std[1], 1e-6);
  std::vector<double> v = {6.0, 5.0};
  s.standardize(v);
  EXPECT_DOUBLE_EQ(v[0], 3.0 / std::sqrt(3.5));
  EXPECT_DOUBLE_EQ(v[1], 0.0);
}

}  // namespace
}  // namespace trajfuse
