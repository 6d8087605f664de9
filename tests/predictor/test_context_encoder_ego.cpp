// The ego block of the context encoder (docs/baselines.md, "The ego
// future"): filled from ego_future in the target's frame, zero when switched
// off or absent. Expected values are rotated by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "predictor/context_encoder.hpp"

namespace trajfuse {
namespace {

// A target driving north (+y) at 2 m/s, now at (10, 20): its frame has +x
// along world +y and +y along world -x.
Sample northbound_target() {
  Sample s;
  s.id = "t";
  for (int k = 0; k < 8; ++k) s.history.push_back(Point2(10.0, 20.0 - 1.0 * (7 - k)));
  s.heading = M_PI / 2;
  s.length = 4.5;
  s.width = 1.8;
  return s;
}

std::vector<double> encode(const Sample& s, const ContextEncoderConfig& c) {
  std::vector<double> out(static_cast<std::size_t>(c.length()));
  encode_context(s, c, agent_frame(s, c.min_heading_step), out);
  return out;
}

TEST(ContextEncoderEgo, EgoFutureIsWrittenInTheTargetsFrame) {
  Sample s = northbound_target();
  // The ego 3 m to the east and 5..10 m north of the target: in the target's
  // frame that is 5..10 m ahead and 3 m to its right (y = -3).
  s.ego_future = std::vector<Point2>{};
  for (int t = 1; t <= 6; ++t) s.ego_future->push_back(Point2(13.0, 24.0 + t));
  const ContextEncoderConfig c;
  const auto f = encode(s, c);
  const int o = c.ego_offset();
  for (int t = 0; t < 6; ++t) {
    EXPECT_NEAR(f[o + 2 * t], 5.0 + t, 1e-12) << "step " << t + 1;
    EXPECT_NEAR(f[o + 2 * t + 1], -3.0, 1e-12) << "step " << t + 1;
  }
  EXPECT_EQ(f[o + 12], 1.0);  // present flag
  EXPECT_EQ(c.length(), o + 13);
}

TEST(ContextEncoderEgo, UseEgoFalseZeroesTheBlockAndNothingElse) {
  Sample s = northbound_target();
  s.ego_future = std::vector<Point2>(6, Point2(13.0, 30.0));
  ContextEncoderConfig on, off;
  off.use_ego = false;
  const auto f = encode(s, on), g = encode(s, off);
  ASSERT_EQ(f.size(), g.size());
  const auto o = static_cast<std::size_t>(on.ego_offset());
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (i >= o) {
      EXPECT_EQ(g[i], 0.0) << "feature " << i;
    } else {
      EXPECT_EQ(g[i], f[i]) << "feature " << i;
    }
  }
  EXPECT_NEAR(f[o], 10.0, 1e-12);  // on: the ego is 10 m ahead (30 - 20)
}

TEST(ContextEncoderEgo, MissingEgoFutureLeavesTheBlockZero) {
  const Sample s = northbound_target();  // ego_future unset
  const ContextEncoderConfig c;
  const auto f = encode(s, c);
  for (std::size_t i = static_cast<std::size_t>(c.ego_offset()); i < f.size(); ++i) EXPECT_EQ(f[i], 0.0);
}

}  // namespace
}  // namespace trajfuse
