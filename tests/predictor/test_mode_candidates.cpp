#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "predictor/errors.hpp"
#include "predictor/mode_candidates.hpp"

namespace trajfuse {
namespace {

std::vector<Point2> straight_line(double speed, double dt = 0.5, int n = 8) {
  std::vector<Point2> h;
  for (int i = 0; i < n; ++i) h.emplace_back(speed * dt * i, 0.0);
  return h;
}

// Positions x(t) = v0 t + a t^2 / 2 along +x, sampled every dt.
std::vector<Point2> constant_acceleration(double v0, double a, double dt = 0.5, int n = 8) {
  std::vector<Point2> h;
  for (int i = 0; i < n; ++i) {
    const double t = dt * i;
    h.emplace_back(v0 * t + 0.5 * a * t * t, 0.0);
  }
  return h;
}

std::array<double, 5> softmax(std::array<double, 5> s) {
  double total = 0;
  for (double& v : s) total += (v = std::exp(v));
  for (double& v : s) v /= total;
  return s;
}

int argmax(const std::array<double, 5>& p) {
  return static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
}

TEST(ModeCandidates, NoiseFreeStraightHistoryGivesCvCandidateContinuingTheLine) {
  const CandidateGenerator gen{PredictorConfig{}};
  const CandidateSet set = gen.generate(straight_line(10.0));
  // Observations are exact and f reproduces them, so every innovation is 0.
  EXPECT_NEAR(set.state[0], 35.0, 1e-12);
  EXPECT_NEAR(set.state[1], 0.0, 1e-12);
  EXPECT_NEAR(set.state[2], 0.0, 1e-12);
  EXPECT_NEAR(set.state[3], 10.0, 1e-12);
  const auto& cv = set.candidates[kCv];
  ASSERT_EQ(cv.rows(), 6);
  for (int t = 0; t < 6; ++t) {
    EXPECT_NEAR(cv(t, 0), 35.0 + 5.0 * (t + 1), 1e-9);
    EXPECT_NEAR(cv(t, 1), 0.0, 1e-12);
  }
}

TEST(ModeCandidates, LongitudinalCandidatesFollowConstantAccelerationKinematics) {
  const CandidateGenerator gen{PredictorConfig{}};
  const CandidateSet set = gen.generate(straight_line(10.0));
  for (int n = 1; n <= 6; ++n) {
    const double t = 0.5 * n;
    // a_rep = 0, so Accel uses a = 1.5 and Decel a = -2 (speed stays > 0).
    EXPECT_NEAR(set.candidates[kAccel](n - 1, 0), 35.0 + 10.0 * t + 0.75 * t * t, 1e-9);
    EXPECT_NEAR(set.candidates[kDecel](n - 1, 0), 35.0 + 10.0 * t - 1.0 * t * t, 1e-9);
  }
}

TEST(ModeCandidates, TurnCandidatesUseTheMinimumTurnRateAndMirrorEachOther) {
  const CandidateGenerator gen{PredictorConfig{}};
  const CandidateSet set = gen.generate(straight_line(10.0));
  double x = 35.0, y = 0.0;
  for (int k = 0; k < 6; ++k) {
    const double theta_mid = 0.18 * 0.5 * k + 0.18 * 0.25;
    x += 5.0 * std::cos(theta_mid);
    y += 5.0 * std::sin(theta_mid);
    EXPECT_NEAR(set.candidates[kLeft](k, 0), x, 1e-9);
    EXPECT_NEAR(set.candidates[kLeft](k, 1), y, 1e-9);
    EXPECT_NEAR(set.candidates[kRight](k, 0), x, 1e-9);
    EXPECT_NEAR(set.candidates[kRight](k, 1), -y, 1e-9);
  }
}

TEST(ModeCandidates, ModeProbabilitiesAreTheSoftmaxOfTheScoreFormulas) {
  const CandidateGenerator gen{PredictorConfig{}};
  // Constant acceleration of 1 m/s^2: every segment speed grows by exactly 0.5 m/s.
  const CandidateSet set = gen.generate(constant_acceleration(8.0, 1.0));
  EXPECT_NEAR(set.a_rep, 1.0, 1e-12);
  EXPECT_NEAR(set.omega_rep, 0.0, 1e-12);
  const auto expected = softmax({1.2 - 1.0, (1.0 - 0.5) / 0.9, (-1.0 - 0.5) / 0.9,
                                 -0.05 / 0.08 - 1.0 / 3.0, -0.05 / 0.08 - 1.0 / 3.0});
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(set.mode_probs[k], expected[k], 1e-12) << k;
  // Accel uses max(a_rep, 1.5) = 1.5; Decel min(a_rep, -2) = -2.
  EXPECT_DOUBLE_EQ(set.controls[kAccel][0], 1.5);
  EXPECT_DOUBLE_EQ(set.controls[kDecel][0], -2.0);
}

TEST(ModeCandidates, DecelModeStopsAtZeroSpeedAndNeverReverses) {
  const CandidateGenerator gen{PredictorConfig{}};
  // Braking at 4 m/s^2 from 16 m/s: segment speeds 15, 13, ..., 3.
  const CandidateSet set = gen.generate(constant_acceleration(16.0, -4.0));
  EXPECT_NEAR(set.a_rep, -4.0, 1e-12);
  ASSERT_LT(set.state[3], 6.0);  // at most 1.5 s from standstill at 4 m/s^2
  const auto& decel = set.candidates[kDecel];
  const Point2 dir(std::cos(set.state[2]), std::sin(set.state[2]));
  Point2 prev(set.state[0], set.state[1]);
  for (int t = 0; t < decel.rows(); ++t) {
    const Point2 p = decel.row(t).transpose();
    EXPECT_GE((p - prev).dot(dir), 0.0) << "reversed at step " << t;
    prev = p;
  }
  // Stopped by step 4 (2 s): the last steps do not move at all.
  for (int t = 4; t < decel.rows(); ++t) {
    EXPECT_DOUBLE_EQ(decel(t, 0), decel(3, 0));
    EXPECT_DOUBLE_EQ(decel(t, 1), decel(3, 1));
  }
}

TEST(ModeCandidates, BrakingHistoryMakesDecelMostProbable) {
  const CandidateGenerator gen{PredictorConfig{}};
  const CandidateSet set = gen.generate(constant_acceleration(16.0, -4.0));
  EXPECT_EQ(argmax(set.mode_probs), kDecel);
}

TEST(ModeCandidates, LeftTurningHistoryMakesLeftMostProbable) {
  // Counter-clockwise on a circle of radius 30 m at 10 m/s (omega = 1/3 rad/s).
  const double R = 30.0, omega = 10.0 / R;
  std::vector<Point2> h;
  for (int i = 0; i < 8; ++i) {
    const double phi = omega * 0.5 * i - kPi / 2;
    h.emplace_back(R * std::cos(phi), R + R * std::sin(phi));
  }
  const CandidateGenerator gen{PredictorConfig{}};
  const CandidateSet set = gen.generate(h);
  // Equal chords turn by exactly omega * dt each step.
  EXPECT_NEAR(set.omega_rep, omega, 1e-9);
  EXPECT_NEAR(set.a_rep, 0.0, 1e-9);
  EXPECT_EQ(argmax(set.mode_probs), kLeft);
  EXPECT_DOUBLE_EQ(set.controls[kLeft][1], set.omega_rep);  // max(omega_rep, 0.18)
  EXPECT_DOUBLE_EQ(set.controls[kRight][1], -0.18);
}

TEST(ModeCandidates, RightTurningHistoryMakesRightMostProbable) {
  const double R = 25.0, omega = 8.0 / R;
  std::vector<Point2> h;
  for (int i = 0; i < 8; ++i) {
    const double phi = kPi / 2 - omega * 0.5 * i;
    h.emplace_back(R * std::cos(phi), R * std::sin(phi) - R);
  }
  const CandidateSet set = CandidateGenerator{PredictorConfig{}}.generate(h);
  EXPECT_NEAR(set.omega_rep, -omega, 1e-9);
  EXPECT_EQ(argmax(set.mode_probs), kRight);
}

TEST(ModeCandidates, StationaryHistoryHasHeadingZeroSpeedZeroAndFiniteCovariance) {
  const std::vector<Point2> h(8, Point2(12.5, -3.0));
  const CandidateSet set = CandidateGenerator{PredictorConfig{}}.generate(h);
  EXPECT_DOUBLE_EQ(set.state[0], 12.5);
  EXPECT_DOUBLE_EQ(set.state[1], -3.0);
  EXPECT_DOUBLE_EQ(set.state[2], 0.0);
  EXPECT_DOUBLE_EQ(set.state[3], 0.0);
  EXPECT_TRUE(set.covariance.allFinite());
  for (int t = 0; t < 6; ++t) {
    EXPECT_DOUBLE_EQ(set.candidates[kCv](t, 0), 12.5);
    EXPECT_DOUBLE_EQ(set.candidates[kCv](t, 1), -3.0);
    // With heading 0 the Accel candidate moves along +x only.
    EXPECT_DOUBLE_EQ(set.candidates[kAccel](t, 1), -3.0);
  }
  const double t6 = 3.0;
  EXPECT_NEAR(set.candidates[kAccel](5, 0), 12.5 + 0.75 * t6 * t6, 1e-9);
}

TEST(ModeCandidates, MotionSummaryComesFromStateControlsAndCovariance) {
  const CandidateSet set = CandidateGenerator{PredictorConfig{}}.generate(constant_acceleration(5.0, 2.0));
  EXPECT_DOUBLE_EQ(set.motion_summary[0], set.state[3]);
  EXPECT_DOUBLE_EQ(set.motion_summary[1], set.a_rep);
  EXPECT_DOUBLE_EQ(set.motion_summary[2], set.omega_rep);
  EXPECT_DOUBLE_EQ(set.motion_summary[3], std::sqrt(set.covariance(0, 0) + set.covariance(1, 1)));
  EXPECT_DOUBLE_EQ(set.motion_summary[4], std::sqrt(set.covariance(3, 3)));
}

TEST(ModeCandidates, WorksForOtherHistoryLengthsAndHorizons) {
  PredictorConfig c;
  c.history = 12;
  c.horizon = 10;
  const CandidateSet set = CandidateGenerator{c}.generate(straight_line(6.0, 0.5, 12));
  EXPECT_EQ(set.candidates[kCv].rows(), 10);
  EXPECT_NEAR(set.candidates[kCv](9, 0), 6.0 * 0.5 * 11 + 3.0 * 10, 1e-9);
  // Three points are enough for the EKF; two are not.
  const CandidateSet short_set = CandidateGenerator{PredictorConfig{}}.generate(straight_line(6.0, 0.5, 3));
  EXPECT_NEAR(short_set.candidates[kCv](0, 0), 6.0 + 3.0, 1e-9);
  EXPECT_THROW(CandidateGenerator{PredictorConfig{}}.generate(straight_line(6.0, 0.5, 2)), InputError);
}

// Random histories: noisy, turning, braking, accelerating, standing.
std::vector<Point2> random_history(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, u(rng) < 0.5 ? 0.0 : 0.3);
  double theta = (u(rng) * 2 - 1) * kPi, v = u(rng) * 30.0;
  const double a = (u(rng) * 2 - 1) * 5.0, omega = (u(rng) * 2 - 1) * 0.6;
  Point2 p(u(rng) * 200 - 100, u(rng) * 200 - 100);
  std::vector<Point2> h;
  for (int i = 0; i < 8; ++i) {
    h.push_back(p + Point2(noise(rng), noise(rng)));
    p += Point2(std::cos(theta), std::sin(theta)) * v * 0.5;
    v = std::max(0.0, v + a * 0.5);
    theta += omega * 0.5;
  }
  return h;
}

TEST(ModeCandidatesProperty, CovarianceIsSymmetricPositiveDefiniteAndOutputsFinite) {
  std::mt19937_64 rng(7);
  const CandidateGenerator gen{PredictorConfig{}};
  CandidateSet set;
  for (int trial = 0; trial < 2000; ++trial) {
    const auto h = random_history(rng);
    gen.generate(h, set);
    ASSERT_TRUE(set.state.allFinite()) << trial;
    ASSERT_TRUE(set.covariance.allFinite()) << trial;
    EXPECT_EQ(set.covariance, set.covariance.transpose()) << trial;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(set.covariance);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << trial;
    EXPECT_GE(set.state[2], -kPi);
    EXPECT_LT(set.state[2], kPi);
    EXPECT_GE(set.state[3], 0.0);
    double total = 0;
    for (double p : set.mode_probs) {
      EXPECT_GT(p, 0.0);
      total += p;
    }
    EXPECT_NEAR(total, 1.0, 1e-12);
    for (const auto& c : set.candidates) ASSERT_TRUE(c.allFinite());
    for (double s : set.motion_summary) ASSERT_TRUE(std::isfinite(s));
  }
}

TEST(ModeCandidatesProperty, OutputIsIndependentOfTranslation) {
  std::mt19937_64 rng(11);
  const CandidateGenerator gen{PredictorConfig{}};
  for (int trial = 0; trial < 200; ++trial) {
    auto h = random_history(rng);
    auto shifted = h;
    for (auto& p : shifted) p += Point2(1000.0, -500.0);
    const CandidateSet a = gen.generate(h), b = gen.generate(shifted);
    EXPECT_NEAR(a.state[2], b.state[2], 1e-9);
    EXPECT_NEAR(a.state[3], b.state[3], 1e-9);
    for (int k = 0; k < 5; ++k) {
      EXPECT_NEAR(a.mode_probs[k], b.mode_probs[k], 1e-9);
      EXPECT_NEAR(a.candidates[k](5, 0) + 1000.0, b.candidates[k](5, 0), 1e-7);
    }
  }
}

TEST(ModeCandidatesProperty, CandidatesEqualRepeatedTransitionsBitForBit) {
  std::mt19937_64 rng(3);
  const PredictorConfig config;
  const CandidateGenerator gen{config};
  const UnicycleModel model(config.dt, config.v_max);
  for (int trial = 0; trial < 300; ++trial) {
    const CandidateSet set = gen.generate(random_history(rng));
    for (int k = 0; k < kNumModes; ++k) {
      UnicycleModel::State x = set.state;
      for (int t = 0; t < config.horizon; ++t) {
        x = model.f(x, set.controls[k]);
        ASSERT_EQ(set.candidates[k](t, 0), x[0]) << "mode " << k << " step " << t;
        ASSERT_EQ(set.candidates[k](t, 1), x[1]) << "mode " << k << " step " << t;
      }
    }
  }
}

TEST(ValidateHistory, RejectsWrongLengthsAndNonFinitePoints) {
  std::vector<Point2> h = straight_line(5.0);
  EXPECT_NO_THROW(validate_history(h, 8));
  EXPECT_THROW(validate_history(h, 6), InputError);
  h[3].y() = std::nan("");
  EXPECT_THROW(validate_history(h, 8), InputError);
  h[3].y() = INFINITY;
  EXPECT_THROW(validate_history(h, 8), InputError);
}

}  // namespace
}  // namespace trajfuse
