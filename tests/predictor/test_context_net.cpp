#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "predictor/baseline_cv.hpp"
#include "predictor/context_net.hpp"
#include "predictor/errors.hpp"
#include "predictor/math.hpp"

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

// ---------------------------------------------------------------- encoder (issue #5)

// A target driving along +x at 10 m/s, now at (50, 0), 4.5 m long; the
// neighbours are placed by the tests.
Sample cruising_target() {
  Sample s;
  s.id = "target";
  for (int k = -7; k <= 0; ++k) s.history.push_back(Point2(50.0 + 5.0 * k, 0.0));
  s.length = 4.5;
  s.width = 1.8;
  return s;
}

// A neighbour at `now` heading `heading` that moved `step` per 0.5 s, the
// step before that being `prev_step` long (so its acceleration is known).
Neighbor vehicle(const std::string& id, Point2 now, double heading, double step, double prev_step) {
  Neighbor nb;
  nb.id = id;
  const Point2 dir(std::cos(heading), std::sin(heading));
  nb.history = {now - (step + prev_step) * dir, now - step * dir, now};
  nb.heading = heading;
  nb.speed = step / 0.5;
  nb.length = 5.0;
  nb.width = 2.0;
  return nb;
}

std::vector<double> encoded(const Sample& s, const ContextEncoderConfig& c) {
  std::vector<double> out(static_cast<std::size_t>(c.length()));
  encode_context(s, c, agent_frame(s, c.min_heading_step), out);
  return out;
}

std::vector<double> slot(const std::vector<double>& f, const ContextEncoderConfig& c, int k) {
  const auto b = f.begin() + c.interactions_offset() + k * c.interaction_block();
  return std::vector<double>(b, b + c.interaction_block());
}

TEST(ContextEncoder, LeaderSlotHoldsGapClosingSpeedAndItsAcceleration) {
  const ContextEncoderConfig c;
  Sample s = cruising_target();
  // 20 m ahead in the own lane, 6 m/s after 7 m/s (braking at -2 m/s^2).
  s.neighbors.push_back(vehicle("lead", Point2(70.0, 0.4), 0.0, 3.0, 3.5));
  const auto f = encoded(s, c);
  const auto lead = slot(f, c, 0);
  const double gap = 20.0 - 0.5 * (4.5 + 5.0);  // bumper to bumper
  EXPECT_DOUBLE_EQ(lead[0], 1.0);
  EXPECT_NEAR(lead[1], gap, 1e-12);
  EXPECT_NEAR(lead[2], 0.4, 1e-12);
  EXPECT_NEAR(lead[3], 6.0 - 10.0, 1e-12);  // it is 4 m/s slower
  EXPECT_NEAR(lead[4], (6.0 - 7.0) / 0.5, 1e-12);
  EXPECT_NEAR(lead[5], 4.0 / gap, 1e-12);  // the gap closes at 4 m/s
  for (int k = 1; k < 4; ++k) {
    for (double x : slot(f, c, k)) EXPECT_EQ(x, 0.0) << "slot " << k;
  }
  // The target block: speed 10, no acceleration, not at rest.
  EXPECT_NEAR(f[16], 10.0, 1e-12);
  EXPECT_NEAR(f[17], 0.0, 1e-12);
  EXPECT_EQ(f[18], 0.0);
}

TEST(ContextEncoder, SlotsSortFollowerSidesAndIgnoreOncomingTraffic) {
  const ContextEncoderConfig c;
  Sample s = cruising_target();
  s.neighbors.push_back(vehicle("oncoming", Point2(60.0, 0.0), kPi, 5.0, 5.0));   // own corridor, wrong way
  s.neighbors.push_back(vehicle("far_lead", Point2(90.0, 0.0), 0.0, 5.0, 5.0));   // behind the nearer leader
  s.neighbors.push_back(vehicle("lead", Point2(80.0, 0.0), 0.0, 5.0, 5.0));
  s.neighbors.push_back(vehicle("follow", Point2(40.0, -0.5), 0.0, 6.0, 6.0));   // 12 m/s, catching up
  s.neighbors.push_back(vehicle("left", Point2(55.0, 3.2), 0.0, 5.0, 5.0));
  s.neighbors.push_back(vehicle("right", Point2(62.0, -3.4), 0.0, 5.0, 5.0));
  s.neighbors.push_back(vehicle("beside_behind", Point2(45.0, 3.2), 0.0, 5.0, 5.0));  // left, but behind: no slot
  const auto f = encoded(s, c);
  EXPECT_NEAR(slot(f, c, 0)[1], 30.0 - 4.75, 1e-12);   // the nearer leader, not the oncoming car
  const auto follow = slot(f, c, 1);
  EXPECT_NEAR(follow[1], 10.0 - 4.75, 1e-12);
  EXPECT_NEAR(follow[3], 2.0, 1e-12);
  EXPECT_NEAR(follow[5], 2.0 / (10.0 - 4.75), 1e-12);  // the follower closes in
  EXPECT_NEAR(slot(f, c, 2)[2], 3.2, 1e-12);
  EXPECT_NEAR(slot(f, c, 2)[1], 5.0 - 4.75, 1e-12);
  EXPECT_NEAR(slot(f, c, 3)[2], -3.4, 1e-12);
}

TEST(ContextEncoder, AbsentNeighboursAreMaskedToZero) {
  ContextEncoderConfig c;
  c.max_neighbors = 6;  // the optional nearest-neighbour block too
  Sample s = cruising_target();
  const auto alone = encoded(s, c);
  for (int i = c.neighbors_offset(); i < c.lanes_offset(); ++i) EXPECT_EQ(alone[i], 0.0) << i;
  // With traffic present but the switch off, the neighbour and interaction blocks stay zero.
  s.neighbors.push_back(vehicle("lead", Point2(70.0, 0.0), 0.0, 3.0, 3.5));
  s.neighbors.push_back(vehicle("left", Point2(55.0, 3.2), 0.0, 5.0, 5.0));
  c.use_neighbors = false;
  const auto off = encoded(s, c);
  EXPECT_EQ(off, alone);
  c.use_neighbors = true;
  c.use_interactions = false;
  const auto no_slots = encoded(s, c);
  for (int i = c.interactions_offset(); i < c.lanes_offset(); ++i) EXPECT_EQ(no_slots[i], 0.0) << i;
  EXPECT_EQ(no_slots[c.neighbors_offset() + 7], 1.0);  // the nearest-neighbour block still sees them
}

TEST(ContextEncoder, AtRestFlagAndAccelerationOfTheTarget) {
  const ContextEncoderConfig c;
  Sample parked;
  parked.id = "parked";
  for (int k = 0; k < 8; ++k) parked.history.push_back(Point2(3.0, 4.0 + 0.01 * k));
  parked.heading = 1.0;
  EXPECT_EQ(encoded(parked, c)[18], 1.0);
  // Braking: steps of 4 m then 3 m: speed 6 m/s, acceleration (6 - 8) / 0.5.
  Sample braking = cruising_target();
  braking.history[6] = braking.history[5] + Point2(4.0, 0.0);
  braking.history[7] = braking.history[6] + Point2(3.0, 0.0);
  const auto f = encoded(braking, c);
  EXPECT_NEAR(f[16], 6.0, 1e-12);
  EXPECT_NEAR(f[17], -4.0, 1e-12);
  EXPECT_EQ(f[18], 0.0);
}

TEST(ContextEncoder, WholeSceneRotatedAndMovedEncodesTheSame) {
  ContextEncoderConfig c;
  c.max_neighbors = 6;  // every block, the optional nearest-neighbour one included
  Sample s = cruising_target();
  s.history[7] += Point2(0.0, 0.3);  // a slight drift so the frame is not the world axes
  s.neighbors.push_back(vehicle("lead", Point2(70.0, 0.4), 0.02, 3.0, 3.5));
  s.neighbors.push_back(vehicle("follow", Point2(40.0, -0.5), -0.01, 6.0, 6.0));
  s.neighbors.push_back(vehicle("left", Point2(58.0, 3.2), 0.0, 5.0, 5.0));
  s.neighbors.push_back(vehicle("oncoming", Point2(60.0, -3.0), kPi, 5.0, 5.0));
  LaneCenterline lane;
  lane.lane = "l0";
  for (int k = 0; k < 11; ++k) lane.points.push_back(Point2(50.0 + 5.0 * k, 0.02 * k * k));
  s.map.push_back(lane);
  s.ego_future = std::vector<Point2>{};
  for (int t = 1; t <= 6; ++t) s.ego_future->push_back(Point2(49.0 + 3.0 * t, 3.0));
  // Any rigid motion of the world: rotate by 2.1 rad about the origin, then shift.
  const double a = 2.1;
  const Point2 shift(-300.0, 125.0);
  auto move = [&](const Point2& p) -> Point2 {
    return Point2(std::cos(a) * p.x() - std::sin(a) * p.y(), std::sin(a) * p.x() + std::cos(a) * p.y()) + shift;
  };
  Sample m = s;
  for (auto& p : m.history) p = move(p);
  m.heading = s.heading + a;
  for (auto& nb : m.neighbors) {
    for (auto& p : nb.history) p = move(p);
    nb.heading += a;
  }
  for (auto& p : m.map[0].points) p = move(p);
  for (auto& p : *m.ego_future) p = move(p);
  const auto f = encoded(s, c), g = encoded(m, c);
  ASSERT_EQ(f.size(), g.size());
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_NEAR(f[i], g[i], 1e-9) << "feature " << i;
  EXPECT_EQ(slot(f, c, 0)[0], 1.0);  // the scene does exercise the slots
  EXPECT_EQ(slot(f, c, 1)[0], 1.0);
  EXPECT_EQ(slot(f, c, 2)[0], 1.0);
}

TEST(ContextNet, RestGateStandsAParkedCarStillAndKeepsTheOtherModes) {
  auto model = [](bool gate) {
    ContextNetModel m;
    m.config.rest_gate = gate;
    const int F = m.config.encoder.length();
    m.stats.mean.assign(F, 0.0);
    m.stats.std.assign(F, 10.0);
    std::vector<int> sizes = {F};
    sizes.insert(sizes.end(), m.config.hidden.begin(), m.config.hidden.end());
    sizes.push_back(m.config.output_size());
    m.network = DenseNetwork<double>(sizes);
    m.network.initialize(3);  // random output layer: the modes are not constant velocity
    return m;
  };
  Sample parked;
  parked.id = "parked";
  for (int k = 0; k < 8; ++k) parked.history.push_back(Point2(3.0, 4.0 + 0.02 * k));  // 0.04 m/s
  const Sample moving = cruising_target();
  const std::vector<Sample> agents = {parked, moving};
  std::vector<Prediction> gated, free;
  ContextNetPredictor(model(true)).predict(agents, 6, gated);
  ContextNetPredictor(model(false)).predict(agents, 6, free);
  const std::size_t best = static_cast<std::size_t>(&free[0].most_probable() - free[0].modes.data());
  for (int t = 0; t < 6; ++t) EXPECT_EQ(gated[0].most_probable().row(t), parked.history.back().transpose());
  EXPECT_GT((free[0].modes[best].row(5).transpose() - parked.history.back()).norm(), 1e-3);
  EXPECT_EQ(gated[0].probs, free[0].probs);
  for (std::size_t k = 0; k < free[0].modes.size(); ++k) {
    if (k != best) {
      EXPECT_EQ(gated[0].modes[k], free[0].modes[k]) << k;
    }
  }
  for (std::size_t k = 0; k < free[1].modes.size(); ++k) EXPECT_EQ(gated[1].modes[k], free[1].modes[k]) << k;
}

TEST(ContextNetConfig, ShippedFileEqualsTheDefaults) {
  const ContextNetConfig from_file = load_context_net_config(std::string(TRAJFUSE_SOURCE_DIR) + "/configs/context_net.yaml");
  EXPECT_EQ(context_net_config_to_json(from_file), context_net_config_to_json(ContextNetConfig{}));
  EXPECT_THROW(context_net_config_from_yaml("network:\n  layers: 3\n", "x.yaml"), InputError);
}

}  // namespace
}  // namespace trajfuse
