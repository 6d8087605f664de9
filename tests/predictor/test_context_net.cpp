#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "predictor/baseline_cv.hpp"
#include "predictor/context_net.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {
namespace {

// Straight histories whose futures follow the lane ahead: a left bend, a
// right bend or straight on. The history alone cannot tell which; the map can.
std::vector<Sample> lane_following_samples(int n, std::uint64_t seed, bool with_map = true) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> speed(6.0, 14.0), heading(-3.1, 3.1), pos(-200.0, 200.0);
  std::uniform_int_distribution<int> bend(-1, 1);
  std::vector<Sample> out;
  for (int i = 0; i < n; ++i) {
    const double v = speed(rng), h = heading(rng), kappa = bend(rng) / 25.0;
    const Point2 origin(pos(rng), pos(rng));
    const Point2 fwd(std::cos(h), std::sin(h)), left(-std::sin(h), std::cos(h));
    // Arc of curvature kappa starting at the origin along fwd; s = arc length.
    auto on_arc = [&](double s) -> Point2 {
      if (kappa == 0.0) return origin + fwd * s;
      return origin + fwd * (std::sin(kappa * s) / kappa) + left * ((1 - std::cos(kappa * s)) / kappa);
    };
    Sample smp;
    smp.id = "s" + std::to_string(i);
    for (int k = -7; k <= 0; ++k) smp.history.push_back(origin + fwd * (v * 0.5 * k));
    for (int t = 1; t <= 6; ++t) smp.future.push_back(on_arc(v * 0.5 * t));
    smp.heading = h;
    if (with_map) {
      LaneCenterline lane;
      lane.lane = "ahead";
      for (double s = 0; s <= 50.0; s += 5.0) lane.points.push_back(on_arc(s));
      smp.map.push_back(lane);
    }
    out.push_back(std::move(smp));
  }
  return out;
}

double mean_ade(const std::vector<Sample>& samples, const std::vector<Prediction>& preds) {
  double total = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Trajectory& m = preds[i].most_probable();
    for (int t = 0; t < 6; ++t) total += (m.row(t).transpose() - samples[i].future[t]).norm() / 6.0;
  }
  return total / static_cast<double>(samples.size());
}

ContextNetConfig small_config() {
  ContextNetConfig c;
  c.epochs = 25;
  c.hidden = {64, 64};
  c.modes = 3;
  return c;
}

TEST(ContextNet, LearnsToFollowTheLaneAheadAndNeedsTheMapToDoSo) {
  const auto train = lane_following_samples(3000, 1), heldout = lane_following_samples(500, 2),
             test = lane_following_samples(500, 3);
  ContextNetConfig with_map = small_config();
  ContextNetConfig without_map = small_config();
  without_map.encoder.use_map = false;
  ContextNetPredictor net(train_context_net(train, heldout, with_map));
  ContextNetPredictor blind(train_context_net(train, heldout, without_map));
  std::vector<Prediction> p_net, p_blind, p_cv;
  net.predict(test, 6, p_net);
  blind.predict(test, 6, p_blind);
  ConstantVelocityPredictor().predict(test, 6, p_cv);
  const double ade_net = mean_ade(test, p_net), ade_blind = mean_ade(test, p_blind), ade_cv = mean_ade(test, p_cv);
  // Two thirds of the futures bend away from the straight line CV draws.
  EXPECT_LT(ade_net, 0.5 * ade_cv) << "net " << ade_net << " cv " << ade_cv;
  EXPECT_LT(ade_net, 0.7 * ade_blind) << "net " << ade_net << " blind " << ade_blind;
}

TEST(ContextNet, PredictionsHaveKModesWithProbabilitiesSummingToOne) {
  const auto train = lane_following_samples(300, 4), heldout = lane_following_samples(100, 5);
  ContextNetConfig c = small_config();
  c.epochs = 2;
  ContextNetPredictor net(train_context_net(train, heldout, c));
  std::vector<Prediction> out;
  net.predict(heldout, 6, out);
  ASSERT_EQ(out.size(), heldout.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].id, heldout[i].id);
    ASSERT_EQ(out[i].modes.size(), 3u);
    double total = 0;
    for (double p : out[i].probs) total += p;
    EXPECT_NEAR(total, 1.0, 1e-12);
    for (const auto& m : out[i].modes) EXPECT_TRUE(m.allFinite());
  }
  EXPECT_THROW(net.predict(heldout, 4, out), InputError);
}

TEST(ContextNet, UntrainedOutputLayerStartsAtConstantVelocity) {
  const auto train = lane_following_samples(50, 6), heldout = lane_following_samples(20, 7);
  ContextNetConfig c = small_config();
  c.epochs = 1;
  c.adam.learning_rate = 1e-12;  // effectively no step
  ContextNetPredictor net(train_context_net(train, heldout, c));
  std::vector<Prediction> p_net, p_cv;
  net.predict(heldout, 6, p_net);
  ConstantVelocityPredictor().predict(heldout, 6, p_cv);
  for (std::size_t i = 0; i < heldout.size(); ++i) {
    for (int t = 0; t < 6; ++t) {
      EXPECT_NEAR(p_net[i].modes[0](t, 0), p_cv[i].modes[0](t, 0), 1e-3);
      EXPECT_NEAR(p_net[i].modes[0](t, 1), p_cv[i].modes[0](t, 1), 1e-3);
    }
  }
}

TEST(ContextNet, CheckpointRoundTripIsExactAndTrainingIsDeterministic) {
  const auto train = lane_following_samples(300, 8), heldout = lane_following_samples(100, 9);
  ContextNetConfig c = small_config();
  c.epochs = 3;
  const std::string a = context_net_to_text(train_context_net(train, heldout, c));
  const std::string b = context_net_to_text(train_context_net(train, heldout, c));
  EXPECT_EQ(a, b);
  const std::string again = context_net_to_text(context_net_from_text(a, "mem"));
  EXPECT_EQ(a, again);
  c.seed = 1;
  EXPECT_NE(a, context_net_to_text(train_context_net(train, heldout, c)));
}

TEST(ContextNet, EditedOrTruncatedCheckpointIsAnInputError) {
  const auto train = lane_following_samples(100, 10), heldout = lane_following_samples(50, 11);
  ContextNetConfig c = small_config();
  c.epochs = 1;
  const std::string text = context_net_to_text(train_context_net(train, heldout, c));
  std::string edited = text;
  const auto pos = edited.find("\"bias\":[") + 8;
  edited[pos] = edited[pos] == '1' ? '2' : '1';
  EXPECT_THROW(context_net_from_text(edited, "edited.json"), InputError);
  EXPECT_THROW(context_net_from_text(text.substr(0, text.size() / 2), "cut.json"), InputError);
  try {
    context_net_from_text(edited, "edited.json");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum mismatch"), std::string::npos) << e.what();
  }
}

TEST(ContextNetConfig, ShippedFileEqualsTheDefaults) {
  const ContextNetConfig from_file = load_context_net_config(std::string(TRAJFUSE_SOURCE_DIR) + "/configs/context_net.yaml");
  EXPECT_EQ(context_net_config_to_json(from_file), context_net_config_to_json(ContextNetConfig{}));
  EXPECT_THROW(context_net_config_from_yaml("network:\n  layers: 3\n", "x.yaml"), InputError);
}

}  // namespace
}  // namespace trajfuse
