// trajfuse live's pure tick (closedloop/live_tick.hpp) on hand-built tracks:
// who is predicted (full histories only, the radius around egos), what the
// cv chain predicts (computed here from the points), the egos' warnings,
// and the predictions file's lines; a ticker that reuses last tick's
// samples gives, tick after tick, the samples and predictions of a fresh one.
#include <gtest/gtest.h>

#include <sstream>

#include "closedloop/live_tick.hpp"
#include "predictor/sample.hpp"
#include "predictor/zstd_stream.hpp"

namespace trajfuse::sim {
namespace {

constexpr std::int64_t kTick = 500;

// A track of `points` points ending at `t_end` ms, moving at (vx, vy) m/s.
Track track(const std::string& agent, int points, std::int64_t t_end, double x0, double y0, double vx, double vy) {
  Track t;
  t.source = "sumo";
  t.scene = "s/1";
  t.agent = agent;
  for (int k = 0; k < points; ++k) {
    TrackPoint p;
    p.t_ms = t_end - (points - 1 - k) * kTick;
    const double s = static_cast<double>(p.t_ms) / 1000.0;
    p.x = x0 + vx * s;
    p.y = y0 + vy * s;
    p.heading = std::atan2(vy, vx);
    p.speed = std::hypot(vx, vy);
    p.length = 4.5;
    p.width = 1.8;
    t.points.push_back(p);
  }
  return t;
}

LiveTicker ticker(OnlineVariant v, LiveSelection sel = {}) {
  PredictorConfig pc;
  WindowConfig w;
  return LiveTicker(std::make_unique<OnlineChain>(v, pc, nullptr, std::nullopt), w, WindowContext{}, WarningConfig{},
                    std::move(sel));
}

TEST(LiveTick, EveryVehicleWithAFullHistoryIsPredictedAndOnlyThose) {
  LiveTicker t = ticker(OnlineVariant::cv);
  const std::int64_t now = 20 * kTick;
  TrackSet tracks = {track("a", 8, now, 0, 0, 10, 0), track("b~1", 7, now, 0, 100, 5, 0),  // teleported: 7 points
                     track("c", 12, now, 0, 200, 0, 8), track("gone", 9, now - kTick, 0, 300, 10, 0)};
  const std::vector<std::string> vehicles = {"a", "b", "c", "gone"};
  const LiveTickOutput& out = t.tick(now, tracks, vehicles);
  EXPECT_EQ(out.present, 3u);  // "gone" has no point now
  EXPECT_EQ(out.selected, 3u);
  ASSERT_EQ(out.vehicles, (std::vector<std::string>{"a", "c"}));
  ASSERT_EQ(out.predictions.size(), 2u);
  // Constant velocity from the last two points: now + (k + 1) x the last step.
  const double s = static_cast<double>(now) / 1000.0;
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(out.predictions[0].future(k, 0), 10 * s + 5.0 * (k + 1), 1e-9);
    EXPECT_NEAR(out.predictions[1].future(k, 1), 200 + 8 * s + 4.0 * (k + 1), 1e-9);
  }
  EXPECT_EQ(out.samples[0].agent, "a");
  EXPECT_EQ(out.samples[1].agent, "c");
}

TEST(LiveTick, WithEgosOnlyVehiclesWithinTheRadiusArePredictedAndWarningsFound) {
  LiveSelection sel;
  sel.egos = {"ego"};
  sel.radius = 60.0;
  LiveTicker t = ticker(OnlineVariant::cv, sel);
  const std::int64_t now = 0;  // tracks end at t = 0
  // Head-on at 10 m/s each, 20 m apart: the 4.5 m boxes (+0.3 m margins)
  // overlap at step 2 (1.0 s, within warn_ttc = 3 s), not at step 1 (10 m apart).
  TrackSet tracks = {track("ego", 8, now, 0, 0, 10, 0), track("oncoming", 8, now, 20, 0, -10, 0),
                     track("far", 8, now, 500, 0, 10, 0), track("beside", 8, now, 0, 30, 10, 0)};
  const LiveTickOutput& out = t.tick(now, tracks, {"ego", "oncoming", "far", "beside"});
  EXPECT_EQ(out.present, 4u);
  EXPECT_EQ(out.selected, 3u);
  EXPECT_EQ(out.vehicles, (std::vector<std::string>{"ego", "oncoming", "beside"}));
  ASSERT_EQ(out.warnings.size(), 1u);
  EXPECT_EQ(out.warnings[0].ego, "ego");
  EXPECT_EQ(out.warnings[0].other, "oncoming");
  EXPECT_EQ(out.warnings[0].predicted_step, 2);
  EXPECT_DOUBLE_EQ(out.warnings[0].distance, 20.0);
}

TEST(LiveTick, PredictionLinesReadBackToTheSameDoubles) {
  Trajectory f(2, 2);
  f << 0.1, -2.5e-7, 1234567.8912345678, 3.0;
  std::string line;
  append_live_prediction(line, 12.5, "veh\"1", "veh\"1~2", f);
  const auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j["t"].get<double>(), 12.5);
  EXPECT_EQ(j["id"].get<std::string>(), "veh\"1");
  EXPECT_EQ(j["track"].get<std::string>(), "veh\"1~2");
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(j["future"][k][0].get<double>(), f(k, 0));
    EXPECT_EQ(j["future"][k][1].get<double>(), f(k, 1));
  }
}

TEST(LiveTick, ThePredictionsFileIsAZstdStreamWithAHeaderLine) {
  LiveTicker t = ticker(OnlineVariant::cv);
  TrackSet tracks = {track("a", 8, 0, 0, 0, 10, 0)};
  std::ostringstream bytes;
  LivePredictionWriter w(bytes, {{"variant", "cv"}});
  w.write(t.tick(0, tracks, {"a"}));
  w.finish();
  EXPECT_EQ(w.records(), 1u);
  ZstdReader r;
  std::string text;
  r.feed(bytes.str(), text);
  EXPECT_TRUE(r.at_frame_end());
  EXPECT_EQ(text.substr(0, text.find('\n')), R"({"format":"trajfuse.live_predictions/1","variant":"cv"})");
  EXPECT_NE(text.find(R"({"t":0,"id":"a","track":"a","future":[[5,0],)"), std::string::npos) << text;
}

// Lanes for the vehicles west of x = 40 only, so a reused sample must lose its lanes.
class WestLanes : public MapProvider {
 public:
  std::vector<LaneCenterline> lanes_ahead(const TrackPoint& now) const override {
    if (now.x >= 40.0) return {};
    return {LaneCenterline{"w" + std::to_string(static_cast<int>(now.y)), {{now.x, now.y}, {now.x + 20, now.y}}}};
  }
};

TEST(LiveTick, ReusedSamplesAreAFreshTickersTickAfterTick) {
  PredictorConfig pc;
  WindowConfig w;
  WindowContext ctx;  // noise, drops and a latency: every field of a sample in play
  ctx.seed = 3;
  ctx.perception.position_sigma = 0.2;
  ctx.perception.drop_probability = 0.1;
  ctx.perception.latency = 0.5;
  const WestLanes lanes;
  auto make = [&] {
    LiveTicker t(std::make_unique<OnlineChain>(OnlineVariant::ekf_mean, pc, nullptr, std::nullopt), w, ctx,
                 WarningConfig{}, LiveSelection{});
    t.set_map(&lanes);
    return t;
  };
  LiveTicker reused = make();
  // Dense, sparse, denser, empty, medium: neighbour lists grow and shrink,
  // vehicles come, go and have short histories.
  const std::vector<int> crowd = {14, 3, 25, 0, 9, 18};
  for (std::size_t k = 0; k < crowd.size(); ++k) {
    const std::int64_t now = (30 + static_cast<std::int64_t>(k)) * kTick;
    TrackSet tracks;
    std::vector<std::string> vehicles;
    for (int i = 0; i < crowd[k]; ++i) {
      const int points = 6 + (i * 5 + static_cast<int>(k)) % 6;  // 6 to 11: some too short
      tracks.push_back(track("v" + std::to_string((i * 7 + static_cast<int>(k)) % 31), points, now, 6.0 * (i % 9),
                             4.0 * (i / 9), 3.0 + i % 4, 0.2 * (i % 3)));
      if (i % 4 == 1) tracks.back().points.back().heading.reset();  // derived from the points
      vehicles.push_back(tracks.back().agent);
    }
    LiveTicker fresh = make();
    const LiveTickOutput& a = reused.tick(now, tracks, vehicles);
    const LiveTickOutput& b = fresh.tick(now, tracks, vehicles);
    ASSERT_EQ(a.samples.size(), b.samples.size()) << "tick " << k;
    ASSERT_EQ(a.vehicles, b.vehicles) << "tick " << k;
    std::size_t neighbours = 0;
    for (std::size_t i = 0; i < a.samples.size(); ++i) {
      EXPECT_EQ(sample_to_json(a.samples[i]).dump(), sample_to_json(b.samples[i]).dump()) << "tick " << k << " sample " << i;
      EXPECT_TRUE(a.predictions[i].future == b.predictions[i].future) << "tick " << k << " sample " << i;
      neighbours += a.samples[i].neighbors.size();
    }
    if (crowd[k] >= 9) {
      EXPECT_GT(neighbours, 0u) << "tick " << k;
    }
  }
}

}  // namespace
}  // namespace trajfuse::sim
