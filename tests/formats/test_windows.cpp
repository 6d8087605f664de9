// Windows: tracks -> samples (formats/windows.hpp). Tracks are built by hand so
// every expected number follows from the construction, not from the code.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "formats/windows.hpp"
#include "predictor/errors.hpp"
#include "predictor/math.hpp"

namespace trajfuse {
namespace {

// A track sampled every 0.5 s from t0_ms, position given by f(t seconds).
template <class F>
Track make_track(const std::string& agent, std::int64_t t0_ms, int n, F f, const std::string& scene = "s") {
  Track tr;
  tr.source = "test";
  tr.scene = scene;
  tr.agent = agent;
  tr.type = "car";
  for (int i = 0; i < n; ++i) {
    TrackPoint p;
    p.t_ms = t0_ms + 500 * i;
    const Point2 q = f(static_cast<double>(p.t_ms) / 1000.0);
    p.x = q.x();
    p.y = q.y();
    p.length = 4.0;
    p.width = 2.0;
    p.lane = "lane0";
    tr.points.push_back(p);
  }
  return tr;
}

Point2 cruise(double t) { return {10.0 * t, 0.0}; }

TEST(Windows, StraightTrackGivesOneSampleForEveryFullWindow) {
  // 20 points, H = 8, T = 6: "now" can be point 7 .. point 13, i.e. 7 windows.
  TrackSet tracks = {make_track("a", 0, 20, cruise)};
  const auto samples = build_samples(tracks, WindowConfig{});
  ASSERT_EQ(samples.size(), 7u);
  EXPECT_DOUBLE_EQ(samples.front().t, 3.5);
  EXPECT_DOUBLE_EQ(samples.back().t, 6.5);
}

TEST(Windows, StrideSkipsWindowsCountedFromTheSceneStart) {
  // Now-times 3.5 .. 6.5 s; with a 1 s stride from t = 0 only 4, 5 and 6 s remain.
  TrackSet tracks = {make_track("a", 0, 20, cruise)};
  WindowConfig c;
  c.stride = 1.0;
  const auto samples = build_samples(tracks, c);
  ASSERT_EQ(samples.size(), 3u);
  EXPECT_DOUBLE_EQ(samples[0].t, 4.0);
  EXPECT_DOUBLE_EQ(samples[1].t, 5.0);
  EXPECT_DOUBLE_EQ(samples[2].t, 6.0);
}

TEST(Windows, HistoryAndFutureAreTheTrackPositionsAroundNow) {
  TrackSet tracks = {make_track("a", 0, 14, cruise)};
  const auto samples = build_samples(tracks, WindowConfig{});
  ASSERT_EQ(samples.size(), 1u);
  const Sample& s = samples[0];
  ASSERT_EQ(s.history.size(), 8u);
  ASSERT_EQ(s.future.size(), 6u);
  for (int k = 0; k < 8; ++k) EXPECT_DOUBLE_EQ(s.history[k].x(), 10.0 * 0.5 * k);  // t = 0 .. 3.5 s
  for (int k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(s.future[k].x(), 10.0 * (3.5 + 0.5 * (k + 1)));
  EXPECT_DOUBLE_EQ(s.dt, 0.5);
  EXPECT_DOUBLE_EQ(s.length, 4.0);
  EXPECT_DOUBLE_EQ(s.width, 2.0);
  EXPECT_EQ(s.source, "test");
  EXPECT_EQ(s.regime, "cv");
  EXPECT_FALSE(s.ego_future.has_value());
}

TEST(Windows, SampleIdIsSceneAgentAndTimeInMilliseconds) {
  TrackSet tracks = {make_track("car7", 1000, 14, cruise, "highway/3")};
  const auto samples = build_samples(tracks, WindowConfig{});
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].id, "highway/3/car7/4500");
  EXPECT_EQ(sample_id("x/1", "v", 63500), "x/1/v/63500");
}

TEST(Windows, MissingHeadingIsTakenFromTheLastMovement) {
  // Moving along +y: heading pi/2 although the track has no heading column.
  TrackSet tracks = {make_track("a", 0, 14, [](double t) { return Point2(5.0, 3.0 * t); })};
  const auto samples = build_samples(tracks, WindowConfig{});
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_NEAR(samples[0].heading, kPi / 2, 1e-12);
}

TEST(Windows, NeighborsAreOtherAgentsWithinRadiusNearestFirst) {
  TrackSet tracks = {make_track("a", 0, 14, cruise),
                     make_track("b", 0, 14, [](double t) { return Point2(10.0 * t, 30.0); }),
                     make_track("c", 0, 14, [](double t) { return Point2(10.0 * t, -10.0); }),
                     make_track("d", 0, 14, [](double t) { return Point2(10.0 * t, 50.5); })};
  sort_tracks(tracks);
  const auto samples = build_samples(tracks, WindowConfig{});
  ASSERT_EQ(samples.size(), 4u);  // one per agent at t = 3.5 s, ordered by agent
  const Sample& a = samples[0];
  ASSERT_EQ(a.agent, "a");
  ASSERT_EQ(a.neighbors.size(), 2u);  // d is 50.5 m away
  EXPECT_EQ(a.neighbors[0].id, "c");  // 10 m
  EXPECT_EQ(a.neighbors[1].id, "b");  // 30 m
  EXPECT_EQ(a.neighbors[0].history.size(), 8u);
  EXPECT_DOUBLE_EQ(a.neighbors[0].history.back().y(), -10.0);
  EXPECT_DOUBLE_EQ(a.neighbors[0].speed, 10.0);  // derived: 5 m per 0.5 s
  EXPECT_DOUBLE_EQ(a.neighbors[0].heading, 0.0);
  const Sample& d = samples[3];
  ASSERT_EQ(d.agent, "d");
  ASSERT_EQ(d.neighbors.size(), 1u);  // b at 20.5 m; a at 50.5 and c at 60.5 are too far
  EXPECT_EQ(d.neighbors[0].id, "b");
}

TEST(Windows, NeighborHistoryIsShorterWhenItsTrackStartedLater) {
  // b appears 2 s after a: at a's first window (t = 3.5 s) b has 4 points.
  TrackSet tracks = {make_track("a", 0, 14, cruise),
                     make_track("b", 2000, 20, [](double t) { return Point2(10.0 * t, 5.0); })};
  const auto samples = build_samples(tracks, WindowConfig{});
  ASSERT_FALSE(samples.empty());
  ASSERT_EQ(samples[0].agent, "a");
  ASSERT_EQ(samples[0].neighbors.size(), 1u);
  EXPECT_EQ(samples[0].neighbors[0].history.size(), 4u);
  EXPECT_DOUBLE_EQ(samples[0].neighbors[0].history.front().x(), 20.0);  // b at t = 2.0 s
}

TEST(Windows, NoWindowSpansAGapInATrack) {
  // 30 points with t = 7.5 s missing: a window needs 14 consecutive points,
  // so the 15 points left of the gap hold 2 and the 14 right of it hold 1.
  Track tr = make_track("a", 0, 30, cruise);
  tr.points.erase(tr.points.begin() + 15);
  const auto samples = build_samples({tr}, WindowConfig{});
  ASSERT_EQ(samples.size(), 2u + 1u);
  for (const auto& s : samples) {
    const bool before = s.t + 3.0 < 7.5, after = s.t - 3.5 > 7.5;
    EXPECT_TRUE(before || after) << s.t;
  }
}

TEST(Windows, RegimeIsLabelledFromTheTruth) {
  const double a = 2.0;  // m/s^2: speed grows by 6 m/s over the 3 s horizon
  TrackSet acc = {make_track("a", 0, 14, [&](double t) { return Point2(5.0 * t + 0.5 * a * t * t, 0.0); })};
  EXPECT_EQ(build_samples(acc, WindowConfig{})[0].regime, "accel");
  TrackSet dec = {make_track("a", 0, 14, [&](double t) { return Point2(20.0 * t - 0.5 * a * t * t, 0.0); })};
  EXPECT_EQ(build_samples(dec, WindowConfig{})[0].regime, "decel");
  // A circle of radius 20 m driven counter-clockwise at 10 m/s turns 1.5 rad in 3 s.
  TrackSet left = {make_track("a", 0, 14, [](double t) {
    return Point2(20.0 * std::sin(0.5 * t), 20.0 - 20.0 * std::cos(0.5 * t));
  })};
  EXPECT_EQ(build_samples(left, WindowConfig{})[0].regime, "left");
  TrackSet parked = {make_track("a", 0, 14, [](double) { return Point2(3.0, 4.0); })};
  EXPECT_EQ(build_samples(parked, WindowConfig{})[0].regime, "stationary");
}

TEST(Windows, EgoFutureIsTheEgoTruthFutureAtTheSameTimes) {
  TrackSet tracks = {make_track("a", 0, 14, cruise),
                     make_track("ego", 0, 14, [](double t) { return Point2(7.0 * t, 3.0); })};
  WindowContext ctx;
  ctx.ego_agent = "ego";
  const auto samples = build_samples(tracks, WindowConfig{}, ctx);
  ASSERT_EQ(samples.size(), 2u);
  ASSERT_TRUE(samples[0].ego_future.has_value());
  ASSERT_EQ(samples[0].ego_future->size(), 6u);
  EXPECT_DOUBLE_EQ((*samples[0].ego_future)[0].x(), 7.0 * 4.0);
  EXPECT_DOUBLE_EQ((*samples[0].ego_future)[5].x(), 7.0 * 6.5);
  // The ego's own sample carries no ego future (it would be its own truth).
  ASSERT_EQ(samples[1].agent, "ego");
  EXPECT_FALSE(samples[1].ego_future.has_value());
}

TEST(Windows, EgoFutureIsAbsentWhenTheEgoTrackEndsEarly) {
  TrackSet tracks = {make_track("a", 0, 14, cruise), make_track("ego", 0, 11, cruise)};
  WindowContext ctx;
  ctx.ego_agent = "ego";
  const auto samples = build_samples(tracks, WindowConfig{}, ctx);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_FALSE(samples[0].ego_future.has_value());
}

TEST(Windows, PositionNoiseChangesHistoriesButNeverFutures) {
  TrackSet tracks;
  for (int i = 0; i < 20; ++i) {
    tracks.push_back(make_track("v" + std::to_string(100 + i), 0, 120,
                                [i](double t) { return Point2(10.0 * t, 100.0 * i); }));
  }
  WindowContext ctx;
  ctx.seed = 7;
  ctx.perception.position_sigma = 0.2;
  const auto samples = build_samples(tracks, WindowConfig{}, ctx);
  ASSERT_EQ(samples.size(), 20u * (120 - 13));
  double sum = 0, sum2 = 0;
  int n = 0;
  for (const auto& s : samples) {
    for (int k = 0; k < 6; ++k) EXPECT_EQ(s.future[k].x(), 10.0 * (s.t + 0.5 * (k + 1)));
    // The last history point is new in every window of an agent: independent draws.
    const Point2 truth(10.0 * s.t, s.future[0].y());
    const Point2 e = s.history.back() - truth;
    sum += e.x() + e.y();
    sum2 += e.squaredNorm();
    n += 2;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  // 4280 draws: the mean's standard error is 0.003 m, the s.d.'s about 0.002 m.
  EXPECT_NEAR(mean, 0.0, 0.015);
  EXPECT_NEAR(sd, 0.2, 0.012);
}

TEST(Windows, OverlappingWindowsSeeTheSameNoisyObservation) {
  TrackSet tracks = {make_track("a", 0, 16, cruise)};
  WindowContext ctx;
  ctx.perception.position_sigma = 0.5;
  const auto s = build_samples(tracks, WindowConfig{}, ctx);
  ASSERT_EQ(s.size(), 3u);
  // Window k+1's history is window k's shifted by one point.
  for (int k = 0; k + 1 < 8; ++k) {
    EXPECT_EQ(s[1].history[k], s[0].history[k + 1]);
    EXPECT_EQ(s[2].history[k], s[1].history[k + 1]);
  }
  EXPECT_NE(s[0].history.back().y(), 0.0);
}

TEST(Windows, NoiseIsReproducibleFromTheSeedAndDiffersAcrossSeeds) {
  TrackSet tracks = {make_track("a", 0, 30, cruise)};
  PerceptionConfig p;
  p.position_sigma = 0.2;
  EXPECT_EQ(observed_positions(tracks[0], p, 1), observed_positions(tracks[0], p, 1));
  EXPECT_NE(observed_positions(tracks[0], p, 1), observed_positions(tracks[0], p, 2));
}

TEST(Windows, APointIsPerceivedTheSameWhateverPartOfItsTrackIsGiven) {
  // `trajfuse live` keeps a rolling window of each track: the noise of a past
  // point must not move when older points leave the window.
  const Track full = make_track("a", 0, 40, cruise);
  Track tail = full;
  tail.points.erase(tail.points.begin(), tail.points.begin() + 13);
  PerceptionConfig p;
  p.position_sigma = 0.2;
  const auto whole = observed_positions(full, p, 3);
  const auto part = observed_positions(tail, p, 3);
  ASSERT_EQ(part.size(), whole.size() - 13);
  for (std::size_t i = 0; i < part.size(); ++i) {
    EXPECT_EQ(part[i], whole[i + 13]) << i;
    EXPECT_NE(part[i], Point2(tail.points[i].x, tail.points[i].y)) << i;  // noise was added
  }
}

TEST(Windows, DroppedObservationsRepeatTheLastDeliveredOne) {
  Track tr = make_track("a", 0, 4000, cruise);
  PerceptionConfig p;
  p.drop_probability = 0.3;
  const auto obs = observed_positions(tr, p, 5);
  ASSERT_EQ(obs.size(), tr.points.size());
  EXPECT_EQ(obs[0], Point2(tr.points[0].x, tr.points[0].y));  // the first is never dropped
  int repeats = 0;
  for (std::size_t i = 1; i < obs.size(); ++i) {
    const Point2 truth(tr.points[i].x, tr.points[i].y);
    if (obs[i] == truth) continue;
    EXPECT_EQ(obs[i], obs[i - 1]) << i;  // a drop holds the previous report
    ++repeats;
  }
  // 3999 Bernoulli(0.3) draws: s.d. of the share is 0.007.
  EXPECT_NEAR(repeats / 3999.0, 0.3, 0.03);
}

TEST(Windows, LatencyEndsTheHistoryBeforeNowWhileTheFutureStaysAfterNow) {
  TrackSet tracks = {make_track("a", 0, 16, cruise)};
  WindowContext ctx;
  ctx.perception.latency = 1.0;
  const auto s = build_samples(tracks, WindowConfig{}, ctx);
  // Windows now need 8 + 2 (latency) + 6 points: 16 points give one, at t = 4.5 s.
  ASSERT_EQ(s.size(), 1u);
  EXPECT_DOUBLE_EQ(s[0].t, 4.5);
  EXPECT_DOUBLE_EQ(s[0].history.back().x(), 10.0 * 3.5);
  EXPECT_DOUBLE_EQ(s[0].future.front().x(), 10.0 * 5.0);
}

class FixedMap : public MapProvider {
 public:
  mutable std::vector<std::string> asked;
  std::vector<LaneCenterline> lanes_ahead(const TrackPoint& now) const override {
    asked.push_back(now.lane + "@" + std::to_string(now.t_ms));
    return {{now.lane, {Point2(now.x, now.y), Point2(now.x + 50.0, now.y)}}};
  }
};

TEST(Windows, MapContextComesFromTheProviderAtTheAgentsCurrentPoint) {
  TrackSet tracks = {make_track("a", 0, 14, cruise)};
  FixedMap map;
  WindowContext ctx;
  ctx.map = &map;
  const auto s = build_samples(tracks, WindowConfig{}, ctx);
  ASSERT_EQ(s.size(), 1u);
  ASSERT_EQ(map.asked, std::vector<std::string>{"lane0@3500"});
  ASSERT_EQ(s[0].map.size(), 1u);
  EXPECT_EQ(s[0].map[0].lane, "lane0");
  EXPECT_DOUBLE_EQ(s[0].map[0].points[0].x(), 35.0);
}

TEST(Windows, StatsCountEveryRegime) {
  TrackSet tracks = {make_track("a", 0, 14, cruise),
                     make_track("b", 0, 14, [](double) { return Point2(500.0, 0.0); })};
  const auto stats = build_windows(tracks, WindowConfig{}, {}, [](const Sample&) {});
  EXPECT_EQ(stats.samples, 2u);
  EXPECT_EQ(stats.regimes[static_cast<int>(Regime::kCv)], 1u);
  EXPECT_EQ(stats.regimes[static_cast<int>(Regime::kStationary)], 1u);
  const auto j = stats.regimes_to_json();
  EXPECT_DOUBLE_EQ(j["shares"]["cv"].get<double>(), 0.5);
}

TEST(Windows, InvalidConfigIsAnErrorNamingTheKey) {
  WindowConfig c;
  c.stride = 0.0;
  try {
    c.validate("sim.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("windows.stride"), std::string::npos);
  }
  PerceptionConfig p;
  p.drop_probability = 1.0;
  EXPECT_THROW(p.validate("x"), InputError);
}

}  // namespace
}  // namespace trajfuse
