// The online prediction chain of the closed loop (predictor/online_chain.hpp):
// each variant on hand-built agents, the short-history fallbacks, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "predictor/baseline_external.hpp"
#include "predictor/context_net.hpp"
#include "predictor/errors.hpp"
#include "predictor/fusion_pipeline.hpp"
#include "predictor/online_chain.hpp"
#include "tests/predictor/test_fusion_fixture.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

using Source = OnlinePrediction::Source;

// An agent whose n history points are p0 + k * step, k = 0..n-1.
Sample straight_agent(const std::string& id, int n, Point2 p0, Point2 step) {
  Sample s;
  s.id = id;
  for (int k = 0; k < n; ++k) s.history.push_back(p0 + k * step);
  s.heading = std::atan2(step.y(), step.x());
  s.length = 4.5;
  s.width = 1.8;
  return s;
}

// An agent turning left while braking: a curved, decelerating history.
Sample curved_agent(const std::string& id, int n, double phase) {
  Sample s;
  s.id = id;
  Point2 p(10.0 * phase, -5.0 * phase);
  double theta = 0.3 * phase, v = 12.0;
  for (int k = 0; k < n; ++k) {
    s.history.push_back(p);
    p += 0.5 * v * Point2(std::cos(theta), std::sin(theta));
    theta += 0.1;
    v -= 0.8;
  }
  s.length = 4.5;
  s.width = 1.8;
  return s;
}

// Two modes; the second is the most probable, so taking modes[0] would be caught.
// Mode 1: each point of the last history point shifted by (t, -0.5 t) plus a
// per-agent offset, so every agent's C_0 is distinct.
class TwoModePredictor final : public Predictor {
 public:
  std::string name() const override { return "two_mode"; }
  void predict(std::span<const Sample> agents, int horizon, std::vector<Prediction>& out) override {
    ++calls;
    batch_sizes.push_back(agents.size());
    out.resize(agents.size());
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const Point2 now = agents[i].history.back();
      out[i].id = agents[i].id;
      out[i].modes.assign(2, Trajectory(horizon, 2));
      for (int t = 0; t < horizon; ++t) {
        out[i].modes[0].row(t) = (now + Point2(100.0, 100.0)).transpose();
        out[i].modes[1].row(t) = (now + Point2(t + 1.0, -0.5 * (t + 1.0)) +
                                  Point2(0.01 * static_cast<double>(agents[i].history.size()), 0.0))
                                     .transpose();
      }
      out[i].probs = {0.4, 0.6};
    }
  }
  int calls = 0;
  std::vector<std::size_t> batch_sizes;
};

class ThrowingPredictor final : public Predictor {
 public:
  std::string name() const override { return "thrower"; }
  void predict(std::span<const Sample>, int, std::vector<Prediction>&) override {
    throw RuntimeFailure("model server went away");
  }
};

class ShortAnswerPredictor final : public Predictor {
 public:
  std::string name() const override { return "short"; }
  void predict(std::span<const Sample> agents, int horizon, std::vector<Prediction>& out) override {
    out.assign(agents.size(), Prediction{});
    for (std::size_t i = 0; i < agents.size(); ++i) {
      out[i].modes.assign(1, Trajectory(horizon - 1, 2));
      out[i].modes[0].setZero();
      out[i].probs = {1.0};
    }
  }
};

template <class E, class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return "";
}

std::vector<OnlinePrediction> run(OnlineChain& chain, const std::vector<Sample>& agents) {
  std::vector<OnlinePrediction> out;
  chain.predict(agents, out);
  return out;
}

OnlineChain chain_of(OnlineVariant v, std::unique_ptr<Predictor> baseline = nullptr,
                     std::optional<FusionModel> fusion = std::nullopt) {
  return OnlineChain(v, PredictorConfig{}, std::move(baseline), std::move(fusion));
}

void expect_near(const Trajectory& a, const Trajectory& b, double tol, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  for (int t = 0; t < a.rows(); ++t) {
    EXPECT_NEAR(a(t, 0), b(t, 0), tol) << what << " step " << t;
    EXPECT_NEAR(a(t, 1), b(t, 1), tol) << what << " step " << t;
  }
}

TEST(OnlineVariant, NamesRoundTripAndABadNameListsTheValidOnes) {
  for (const auto& name : {"none", "cv", "ekf_mean", "baseline", "fused", "external", "oracle"}) {
    EXPECT_EQ(to_string(parse_online_variant(name)), name);
  }
  const std::string msg = error_of<InputError>([] { parse_online_variant("kalman"); });
  EXPECT_NE(msg.find("'kalman'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("none, cv, ekf_mean, baseline, fused, external, oracle"), std::string::npos) << msg;
}

TEST(OnlineChain, NoneStandsEveryoneStill) {
  OnlineChain chain = chain_of(OnlineVariant::none);
  const std::vector<Sample> agents = {straight_agent("a", 8, {3.0, 4.0}, {5.0, 0.0}),
                                      straight_agent("b", 4, {0.0, 0.0}, {0.0, 2.0}),
                                      straight_agent("c", 2, {1.0, 1.0}, {1.0, 1.0})};
  const auto out = run(chain, agents);
  ASSERT_EQ(out.size(), 3u);
  const std::vector<Point2> last = {{38.0, 4.0}, {0.0, 6.0}, {2.0, 2.0}};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(out[i].id, agents[i].id);
    ASSERT_EQ(out[i].future.rows(), 6);
    for (int t = 0; t < 6; ++t) {
      EXPECT_EQ(out[i].future(t, 0), last[i].x());
      EXPECT_EQ(out[i].future(t, 1), last[i].y());
    }
  }
  EXPECT_EQ(out[0].source, Source::full);
  EXPECT_EQ(out[1].source, Source::ekf_short);
  EXPECT_EQ(out[2].source, Source::cv_short);
}

TEST(OnlineChain, CvRepeatsTheLastStep) {
  OnlineChain chain = chain_of(OnlineVariant::cv);
  // Last step (3, -1) after a history that started elsewhere: only the last step counts.
  Sample s = straight_agent("a", 8, {0.0, 0.0}, {5.0, 0.0});
  s.history[7] = s.history[6] + Point2(3.0, -1.0);  // now = (33, -1)
  const auto out = run(chain, {s});
  ASSERT_EQ(out[0].future.rows(), 6);
  for (int t = 1; t <= 6; ++t) {
    EXPECT_DOUBLE_EQ(out[0].future(t - 1, 0), 33.0 + 3.0 * t);
    EXPECT_DOUBLE_EQ(out[0].future(t - 1, 1), -1.0 - 1.0 * t);
  }
  EXPECT_EQ(out[0].source, Source::full);
  EXPECT_EQ(out[0].history_points, 8);
}

TEST(OnlineChain, EkfMeanIsTheProbabilityWeightedCandidateMean) {
  const PredictorConfig config;
  const CandidateGenerator generator(config);
  OnlineChain chain = chain_of(OnlineVariant::ekf_mean);
  const Sample s = curved_agent("a", 8, 1.0);
  const auto out = run(chain, {s});
  const CandidateSet c = generator.generate(s.history);
  double total = 0.0;
  for (double p : c.mode_probs) total += p;
  ASSERT_NEAR(total, 1.0, 1e-12);
  for (int t = 0; t < 6; ++t) {
    double x = 0.0, y = 0.0;
    for (int k = 0; k < kNumModes; ++k) {
      x += c.mode_probs[k] * c.candidates[k](t, 0);
      y += c.mode_probs[k] * c.candidates[k](t, 1);
    }
    EXPECT_NEAR(out[0].future(t, 0), x, 1e-12);
    EXPECT_NEAR(out[0].future(t, 1), y, 1e-12);
  }
}

TEST(OnlineChain, EkfMeanOfAStraightCruiseStaysOnItsLine) {
  // Straight along +x at constant speed: a_rep = omega_rep = 0, so the left
  // and right modes are mirror images with equal probability and C_bar has
  // y = 0; accel and decel pull x apart but C_bar stays ahead of "now".
  OnlineChain chain = chain_of(OnlineVariant::ekf_mean);
  const auto out = run(chain, {straight_agent("a", 8, {0.0, 0.0}, {5.0, 0.0})});
  for (int t = 0; t < 6; ++t) {
    EXPECT_NEAR(out[0].future(t, 1), 0.0, 1e-9);
    EXPECT_GT(out[0].future(t, 0), 35.0 + 4.0 * t);
  }
}

TEST(OnlineChain, BaselineIsThePredictorsMostProbableMode) {
  auto predictor = std::make_unique<TwoModePredictor>();
  TwoModePredictor* raw = predictor.get();
  OnlineChain chain = chain_of(OnlineVariant::baseline, std::move(predictor));
  const std::vector<Sample> agents = {straight_agent("a", 8, {0.0, 0.0}, {5.0, 0.0}),
                                      straight_agent("b", 8, {10.0, 10.0}, {0.0, -3.0})};
  const auto out = run(chain, agents);
  EXPECT_EQ(raw->calls, 1);  // one call per tick
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const Point2 now = agents[i].history.back();
    for (int t = 1; t <= 6; ++t) {
      EXPECT_DOUBLE_EQ(out[i].future(t - 1, 0), now.x() + t + 0.08);
      EXPECT_DOUBLE_EQ(out[i].future(t - 1, 1), now.y() - 0.5 * t);
    }
    EXPECT_EQ(out[i].source, Source::full);
  }
}

TEST(OnlineChain, BaselineWithContextNetEqualsThePredictorOnTheSameAgents) {
  // A real context_net (seeded initial weights, default architecture) with
  // neighbours: the chain hands the predictor the agents unchanged.
  auto make = [] {
    ContextNetModel m;
    const int F = m.config.encoder.length();
    m.stats.mean.assign(F, 0.0);
    m.stats.std.assign(F, 10.0);
    std::vector<int> sizes = {F};
    sizes.insert(sizes.end(), m.config.hidden.begin(), m.config.hidden.end());
    sizes.push_back(m.config.output_size());
    m.network = DenseNetwork<double>(sizes);
    m.network.initialize(5);
    return m;
  };
  std::vector<Sample> agents = {curved_agent("a", 8, 0.0), curved_agent("b", 8, 1.0), curved_agent("c", 5, 2.0),
                                curved_agent("d", 8, 3.0)};
  for (auto& a : agents) {
    Neighbor nb;
    nb.id = "n";
    nb.history = {a.history.back() + Point2(8.0, 1.0), a.history.back() + Point2(12.0, 1.0)};
    nb.speed = 8.0;
    nb.length = 4.5;
    a.neighbors.push_back(nb);
  }
  // The predictor on the full-history agents alone (c has 5 points and falls back).
  ContextNetPredictor direct(make());
  std::vector<Prediction> expected;
  direct.predict(std::vector<Sample>{agents[0], agents[1], agents[3]}, 6, expected);
  OnlineChain chain = chain_of(OnlineVariant::baseline, std::make_unique<ContextNetPredictor>(make()));
  const auto out = run(chain, agents);
  const std::vector<std::size_t> full = {0, 1, 3};
  for (std::size_t j = 0; j < full.size(); ++j) {
    expect_near(out[full[j]].future, expected[j].most_probable(), 1e-12, agents[full[j]].id);
  }
  EXPECT_EQ(out[2].source, Source::ekf_short);
}

TEST(OnlineChain, FusedEqualsTheFusionPipelineOverTheBaseline) {
  const FusionModel model = test::small_trained_model();
  FusionPipeline pipeline(model);
  TwoModePredictor reference;
  const test::SyntheticSet set = test::make_synthetic_set("f", 40, 7);
  std::vector<Prediction> c0;
  reference.predict(set.samples, 6, c0);
  OnlineChain chain = chain_of(OnlineVariant::fused, std::make_unique<TwoModePredictor>(), model);
  const auto out = run(chain, set.samples);
  ASSERT_EQ(out.size(), set.samples.size());
  for (std::size_t i = 0; i < set.samples.size(); ++i) {
    const FusionResult r = pipeline.fuse(set.samples[i].history, c0[i].most_probable());
    expect_near(out[i].future, r.fused, 1e-12, set.samples[i].id);
    EXPECT_EQ(out[i].source, Source::full);
  }
  // And the fused output is not simply C_0 (the weights are not one-hot).
  EXPECT_GT((out[3].future - c0[3].most_probable()).norm(), 1e-6);
}

TEST(OnlineChain, ExternalUsesTheOtherProcessesMostProbableMode) {
  // examples/external_predictor.py: mode 0 (p = 0.8) is constant velocity.
  ExternalPredictorOptions o;
  o.command = "/usr/bin/python3 " + test::source_dir() + "/examples/external_predictor.py";
  OnlineChain chain = chain_of(OnlineVariant::external, std::make_unique<ExternalPredictor>(o));
  const auto out = run(chain, {straight_agent("a", 8, {1.0, 2.0}, {2.0, 1.0}), curved_agent("b", 2, 0.0)});
  for (int t = 1; t <= 6; ++t) {
    EXPECT_NEAR(out[0].future(t - 1, 0), 15.0 + 2.0 * t, 1e-9);
    EXPECT_NEAR(out[0].future(t - 1, 1), 9.0 + 1.0 * t, 1e-9);
  }
  EXPECT_EQ(out[1].source, Source::cv_short);
}

TEST(OnlineChain, ShortHistoriesFallBackByLength) {
  const PredictorConfig config;
  const CandidateGenerator generator(config);
  auto predictor = std::make_unique<TwoModePredictor>();
  TwoModePredictor* raw = predictor.get();
  OnlineChain chain = chain_of(OnlineVariant::baseline, std::move(predictor));
  const std::vector<Sample> agents = {curved_agent("h1", 1, 0.0), curved_agent("h2", 2, 1.0),
                                      curved_agent("h3", 3, 2.0), curved_agent("h7", 7, 3.0),
                                      curved_agent("h8", 8, 4.0)};
  const auto out = run(chain, agents);
  const std::vector<Source> sources = {Source::standstill, Source::cv_short, Source::ekf_short, Source::ekf_short,
                                       Source::full};
  for (std::size_t i = 0; i < agents.size(); ++i) {
    EXPECT_EQ(out[i].source, sources[i]) << agents[i].id;
    EXPECT_EQ(out[i].history_points, static_cast<int>(agents[i].history.size()));
  }
  // 1 point: stands still.
  for (int t = 0; t < 6; ++t) EXPECT_EQ(out[0].future.row(t), agents[0].history[0].transpose());
  // 2 points: the one step repeated.
  const Point2 step = agents[1].history[1] - agents[1].history[0];
  for (int t = 1; t <= 6; ++t) {
    expect_near(out[1].future.row(t - 1), (agents[1].history[1] + t * step).transpose(), 1e-12, "h2");
  }
  // 3 and 7 points: C_bar of the EKF over the short history.
  for (std::size_t i : {2u, 3u}) {
    const CandidateSet c = generator.generate(agents[i].history);
    Trajectory mean = Trajectory::Zero(6, 2);
    for (int k = 0; k < kNumModes; ++k) mean += c.mode_probs[k] * c.candidates[k];
    expect_near(out[i].future, mean, 1e-12, agents[i].id);
  }
  // 8 points: the baseline, which saw only that agent.
  ASSERT_EQ(raw->batch_sizes, std::vector<std::size_t>{1});
  EXPECT_NEAR(out[4].future(0, 0), agents[4].history.back().x() + 1.0 + 0.08, 1e-12);
}

TEST(OnlineChain, MixedBatchEqualsAgentByAgent) {
  const FusionModel model = test::small_trained_model();
  std::vector<Sample> agents;
  for (int i = 0; i < 12; ++i) agents.push_back(curved_agent("m" + std::to_string(i), 1 + (i * 5) % 8, 0.7 * i));
  for (OnlineVariant v : {OnlineVariant::none, OnlineVariant::cv, OnlineVariant::ekf_mean, OnlineVariant::baseline,
                          OnlineVariant::fused}) {
    OnlineChain batch = chain_of(v, std::make_unique<TwoModePredictor>(), model);
    OnlineChain single = chain_of(v, std::make_unique<TwoModePredictor>(), model);
    const auto all = run(batch, agents);
    const auto again = run(batch, agents);  // reused buffers give the same answer
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const auto one = run(single, {agents[i]});
      expect_near(all[i].future, one[0].future, 1e-12, to_string(v) + " " + agents[i].id);
      EXPECT_EQ(all[i].source, one[0].source);
      EXPECT_EQ(all[i].future, again[i].future);
      EXPECT_EQ(all[i].id, agents[i].id);
    }
  }
}

TEST(OnlineChain, PredictorFailureIsARuntimeFailureNamingTheVariant) {
  OnlineChain chain = chain_of(OnlineVariant::fused, std::make_unique<ThrowingPredictor>(), test::small_trained_model());
  const std::string msg = error_of<RuntimeFailure>([&] { run(chain, {straight_agent("a", 8, {0, 0}, {1, 0})}); });
  EXPECT_NE(msg.find("'fused'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("thrower"), std::string::npos) << msg;
  EXPECT_NE(msg.find("model server went away"), std::string::npos) << msg;

  OnlineChain bad = chain_of(OnlineVariant::baseline, std::make_unique<ShortAnswerPredictor>());
  const std::string short_msg = error_of<RuntimeFailure>([&] { run(bad, {straight_agent("a", 8, {0, 0}, {1, 0})}); });
  EXPECT_NE(short_msg.find("'baseline'"), std::string::npos) << short_msg;
  EXPECT_NE(short_msg.find("5 points"), std::string::npos) << short_msg;
}

TEST(OnlineChain, NoPredictorCallWithoutFullHistories) {
  // A tick of newcomers only never reaches the (failing) predictor.
  OnlineChain chain = chain_of(OnlineVariant::baseline, std::make_unique<ThrowingPredictor>());
  const auto out = run(chain, {curved_agent("a", 3, 0.0), curved_agent("b", 1, 1.0)});
  EXPECT_EQ(out[0].source, Source::ekf_short);
  EXPECT_EQ(out[1].source, Source::standstill);
  std::vector<OnlinePrediction> empty;
  chain.predict({}, empty);
  EXPECT_TRUE(empty.empty());
}

TEST(OnlineChain, BadInputIsAnInputErrorNamingTheAgent) {
  OnlineChain chain = chain_of(OnlineVariant::cv);
  Sample none;
  none.id = "ghost";
  EXPECT_NE(error_of<InputError>([&] { run(chain, {none}); }).find("'ghost' has 0 history points"),
            std::string::npos);
  const std::string long_msg = error_of<InputError>([&] { run(chain, {straight_agent("old", 9, {0, 0}, {1, 0})}); });
  EXPECT_NE(long_msg.find("'old' has 9"), std::string::npos) << long_msg;
  Sample nan = straight_agent("nan", 8, {0, 0}, {1, 0});
  nan.history[4].y() = std::nan("");
  EXPECT_NE(error_of<InputError>([&] { run(chain, {nan}); }).find("'nan' history point 4"), std::string::npos);
}

TEST(OnlineChain, OracleAndMissingPartsAreInputErrors) {
  OnlineChain oracle = chain_of(OnlineVariant::oracle);
  EXPECT_NE(error_of<InputError>([&] { run(oracle, {straight_agent("a", 8, {0, 0}, {1, 0})}); }).find("oracle"),
            std::string::npos);
  EXPECT_NE(error_of<InputError>([] { chain_of(OnlineVariant::baseline); }).find("needs a baseline"),
            std::string::npos);
  EXPECT_NE(error_of<InputError>([] { chain_of(OnlineVariant::fused, std::make_unique<TwoModePredictor>()); })
                .find("needs a fusion checkpoint"),
            std::string::npos);
  FusionModel other = test::small_trained_model();
  other.predictor.horizon = 4;
  EXPECT_NE(error_of<InputError>([&] {
              chain_of(OnlineVariant::fused, std::make_unique<TwoModePredictor>(), std::move(other));
            }).find("horizon 4"),
            std::string::npos);
}

}  // namespace
}  // namespace trajfuse
