// Footprint geometry of collision warnings (method.md 10): hand-built
// encounters with conflict steps computed by hand in the comments, and the
// separating-axis overlap test against polygon clipping on random rectangles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "eval/warnings.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {
namespace {

constexpr double kDt = 0.5;

// Straight motion from `start` with constant velocity `v` (m/s): steps 1..6.
std::vector<Point2> straight(Point2 start, Point2 v) {
  std::vector<Point2> pts;
  for (int k = 1; k <= 6; ++k) pts.push_back(start + k * kDt * v);
  return pts;
}

FootprintPath path(Point2 now, double heading, const std::vector<Point2>& steps, double length, double width) {
  FootprintPath p;
  p.now = now;
  p.heading_now = heading;
  p.steps = steps;
  p.length = length;
  p.width = width;
  return p;
}

TEST(WarningGeometry, HeadOnApproachConflictsAtTheHandComputedStep) {
  // Ego at x = 0 going +x at 10 m/s, the other at x = 50 going -x at 10 m/s,
  // both 4.0 x 1.8 m, margin 0.3: inflated length 4.6, so they overlap once the
  // centre gap 50 - 10 k (k in steps of 0.5 s: 50 - 2 * 5 k) <= 4.6, i.e.
  // k >= 4.54: step 5, time to conflict 2.5 s <= 3 s -> a warning.
  const auto ego_steps = straight({0, 0}, {10, 0});
  const auto other_steps = straight({50, 0}, {-10, 0});
  const FootprintPath ego = path({0, 0}, 0.0, ego_steps, 4.0, 1.8);
  const FootprintPath other = path({50, 0}, std::numbers::pi, other_steps, 4.0, 1.8);
  const int step = first_conflict_step(ego, other, 0.3);
  EXPECT_EQ(step, 5);
  WarningConfig c;
  EXPECT_TRUE(is_warning(step, kDt, c));
  EXPECT_DOUBLE_EQ(kDt * step, 2.5);
  // Without the margin the gap must reach 4.0: 50 - 10 k <= 4 -> k >= 4.6, still 5;
  // a margin of 3.5 (inflated length 11): 50 - 10 k <= 11 -> k >= 3.9, step 4.
  EXPECT_EQ(first_conflict_step(ego, other, 0.0), 5);
  EXPECT_EQ(first_conflict_step(ego, other, 3.5), 4);
}

TEST(WarningGeometry, CarPassingInTheNextLaneGivesNoConflict) {
  // Lane offset 3.5 m, widths 1.8, margin 0.3: inflated half widths 1.2 + 1.2 =
  // 2.4 < 3.5, so the rectangles never overlap, even while side by side.
  const auto ego_steps = straight({0, 0}, {10, 0});
  const auto other_steps = straight({-10, 3.5}, {20, 0});  // overtakes: alongside at step 2
  const FootprintPath ego = path({0, 0}, 0.0, ego_steps, 4.5, 1.8);
  const FootprintPath other = path({-10, 3.5}, 0.0, other_steps, 4.5, 1.8);
  EXPECT_EQ(first_conflict_step(ego, other, 0.3), 0);
  // The same pass 2.3 m apart (< 2.4): at step 1 the ego is at x = 5, the other
  // at x = 0, and the 5 m gap is within the inflated half lengths 2.55 + 2.55 = 5.1.
  const auto close_steps = straight({-10, 2.3}, {20, 0});
  const FootprintPath close = path({-10, 2.3}, 0.0, close_steps, 4.5, 1.8);
  EXPECT_EQ(first_conflict_step(ego, close, 0.3), 1);
}

TEST(WarningGeometry, StoppedCarAheadConflictsAtTheHandComputedStep) {
  // Stopped car at x = 25 (4.5 x 1.8), ego 4.084 x 1.730 from x = 0 at 10 m/s.
  // Inflated half lengths 2.342 + 2.55 = 4.892: overlap once 25 - 5 k <= 4.892,
  // k >= 4.02 -> step 5 (2.5 s, a warning).
  const auto ego_steps = straight({0, 0}, {10, 0});
  const std::vector<Point2> stopped(6, Point2(25, 0));
  const FootprintPath ego = path({0, 0}, 0.0, ego_steps, 4.084, 1.730);
  const FootprintPath other = path({25, 0}, 0.0, stopped, 4.5, 1.8);
  EXPECT_EQ(first_conflict_step(ego, other, 0.3), 5);
  // From x = -5 the gap 30 - 5 k <= 4.892 needs k >= 5.02: step 6 (3.0 s, still a warning at warn_ttc 3).
  const auto far_steps = straight({-5, 0}, {10, 0});
  const FootprintPath far = path({-5, 0}, 0.0, far_steps, 4.084, 1.730);
  EXPECT_EQ(first_conflict_step(far, other, 0.3), 6);
  EXPECT_TRUE(is_warning(6, kDt, WarningConfig{}));
  WarningConfig tight;
  tight.warn_ttc = 2.9;
  EXPECT_FALSE(is_warning(6, kDt, tight));
}

TEST(WarningGeometry, StandingCarKeepsItsHeading) {
  // A car standing crosswise at (20, 3) with heading +y: its inflated 5.1 m
  // length spans y in [0.45, 5.55], reaching into the ego's lane (ego half
  // width 0.865 + 0.3 = 1.165). Read with heading 0 it would span only
  // y in [1.8, 4.2] and never meet the ego. x extent 20 -+ 1.2; the ego front
  // 5 k + 2.342 reaches 18.8 at k >= 3.29: step 4.
  const auto ego_steps = straight({0, 0}, {10, 0});
  const std::vector<Point2> standing(6, Point2(20, 3));
  const FootprintPath ego = path({0, 0}, 0.0, ego_steps, 4.084, 1.730);
  const FootprintPath crosswise = path({20, 3}, std::numbers::pi / 2, standing, 4.5, 1.8);
  EXPECT_EQ(first_conflict_step(ego, crosswise, 0.3), 4);
  std::vector<double> h;
  footprint_headings(crosswise, 0.10, h);
  ASSERT_EQ(h.size(), 6u);
  for (double v : h) EXPECT_DOUBLE_EQ(v, std::numbers::pi / 2);
  const FootprintPath along = path({20, 3}, 0.0, standing, 4.5, 1.8);
  EXPECT_EQ(first_conflict_step(ego, along, 0.3), 0);
}

TEST(WarningGeometry, HeadingFollowsDisplacementAndHoldsWhileStill) {
  // +x for two steps, then still (plus a 5 cm jitter < 0.10 m), then +y.
  const std::vector<Point2> steps = {{1, 0}, {2, 0}, {2, 0}, {2.05, 0}, {2.05, 1}, {2.05, 2}};
  const FootprintPath p = path({0, 0}, -1.0, steps, 4, 2);
  std::vector<double> h;
  footprint_headings(p, 0.10, h);
  const std::vector<double> expected = {0, 0, 0, 0, std::numbers::pi / 2, std::numbers::pi / 2};
  ASSERT_EQ(h.size(), expected.size());
  for (std::size_t k = 0; k < h.size(); ++k) EXPECT_NEAR(h[k], expected[k], 1e-12) << "step " << k + 1;
  // Standing still from the first step: the current heading is kept.
  const std::vector<Point2> still(6, Point2(0, 0));
  footprint_headings(path({0, 0}, 0.7, still, 4, 2), 0.10, h);
  for (double v : h) EXPECT_DOUBLE_EQ(v, 0.7);
}

TEST(WarningGeometry, DifferentHorizonsAreAnError) {
  const auto a = straight({0, 0}, {1, 0});
  const std::vector<Point2> b(5, Point2(0, 0));
  EXPECT_THROW(first_conflict_step(path({0, 0}, 0, a, 4, 2), path({0, 0}, 0, b, 4, 2), 0.3), InputError);
}

// --- Independent check: Sutherland-Hodgman clipping area of two rectangles.
using Polygon = std::vector<Point2>;

Polygon corners(const OrientedBox& b) {
  const Point2 u(std::cos(b.heading), std::sin(b.heading)), v(-u.y(), u.x());
  const Point2 a = u * b.half_length, w = v * b.half_width;
  return {b.centre + a + w, b.centre - a + w, b.centre - a - w, b.centre + a - w};  // CCW
}

double cross(const Point2& a, const Point2& b) { return a.x() * b.y() - a.y() * b.x(); }

Polygon clip(const Polygon& subject, const Polygon& convex_ccw) {
  Polygon out = subject;
  for (std::size_t e = 0; e < convex_ccw.size() && !out.empty(); ++e) {
    const Point2 p = convex_ccw[e], q = convex_ccw[(e + 1) % convex_ccw.size()];
    auto inside = [&](const Point2& x) { return cross(q - p, x - p) >= 0; };
    Polygon in = out;
    out.clear();
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Point2 cur = in[i], prev = in[(i + in.size() - 1) % in.size()];
      const bool ci = inside(cur), pi = inside(prev);
      auto cut = [&] {
        const Point2 d = cur - prev;
        const double t = cross(q - p, p - prev) / cross(q - p, d);
        return Point2(prev + t * d);
      };
      if (ci) {
        if (!pi) out.push_back(cut());
        out.push_back(cur);
      } else if (pi) {
        out.push_back(cut());
      }
    }
  }
  return out;
}

double area(const Polygon& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return std::abs(a) / 2;
}

TEST(WarningGeometry, SeparatingAxisAgreesWithPolygonClipping) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-6, 6), ang(-4, 4), len(0.5, 3.0), wid(0.25, 1.5);
  int overlapping = 0, separated = 0, borderline = 0;
  for (int n = 0; n < 20000; ++n) {
    const OrientedBox a{Point2(pos(rng), pos(rng)), ang(rng), len(rng), wid(rng)};
    const OrientedBox b{Point2(pos(rng), pos(rng)), ang(rng), len(rng), wid(rng)};
    const double shared = area(clip(corners(a), corners(b)));
    const bool sat = boxes_overlap(a, b);
    if (shared > 1e-9) {
      EXPECT_TRUE(sat) << "case " << n << ": shared area " << shared;
      ++overlapping;
    } else if (shared == 0.0) {
      EXPECT_FALSE(sat) << "case " << n;
      ++separated;
    } else {
      ++borderline;  // a sliver of < 1e-9 m^2: either answer is right
    }
    EXPECT_EQ(sat, boxes_overlap(b, a)) << "case " << n << " is not symmetric";
  }
  // Both outcomes are well represented, so the check can fail either way.
  EXPECT_GT(overlapping, 3000);
  EXPECT_GT(separated, 3000);
  EXPECT_LT(borderline, 20);
}

TEST(WarningGeometry, TouchingBoxesCountAsOverlapping) {
  // Axis-aligned, edges exactly 0 apart: 2 x 1 boxes with centres 2 m apart in x.
  EXPECT_TRUE(boxes_overlap({Point2(0, 0), 0, 1, 0.5}, {Point2(2, 0), 0, 1, 0.5}));
  EXPECT_FALSE(boxes_overlap({Point2(0, 0), 0, 1, 0.5}, {Point2(2.001, 0), 0, 1, 0.5}));
}

}  // namespace
}  // namespace trajfuse
