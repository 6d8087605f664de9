// The neighbour grid (formats/neighbor_grid.hpp) answers exactly what the
// brute-force scan over every point answers, on random data with clusters,
// duplicates, points on cell borders and at exactly the radius.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "formats/neighbor_grid.hpp"

namespace trajfuse {
namespace {

std::vector<int> brute_force(const std::vector<Point2>& pts, const Point2& c, double r) {
  std::vector<int> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if ((pts[i] - c).norm() <= r) out.push_back(static_cast<int>(i));
  }
  return out;
}

TEST(NeighborGrid, EqualsBruteForceOnRandomPoints) {
  std::mt19937_64 rng(19);
  for (const double radius : {50.0, 7.5, 0.0, 1e-3}) {
    std::uniform_real_distribution<double> u(-600.0, 600.0), jitter(-2.0, 2.0);
    std::vector<Point2> pts;
    for (int i = 0; i < 1500; ++i) pts.emplace_back(u(rng), u(rng));
    for (int i = 0; i < 300; ++i) pts.push_back(pts[static_cast<std::size_t>(i)] + Point2(jitter(rng), jitter(rng)));
    for (int i = 0; i < 50; ++i) pts.push_back(pts[static_cast<std::size_t>(i)]);       // duplicates
    for (int i = -5; i <= 5; ++i) pts.emplace_back(i * radius, -i * radius);          // on cell borders
    pts.emplace_back(3.0 + radius, 4.0);                                              // exactly at the radius of (3, 4)
    NeighborGrid grid;
    grid.build(pts, radius);
    std::vector<int> got;
    std::size_t non_empty = 0;
    std::vector<Point2> queries(pts.begin(), pts.begin() + 400);
    for (int i = 0; i < 200; ++i) queries.emplace_back(u(rng), u(rng));
    queries.emplace_back(3.0, 4.0);
    for (const Point2& q : queries) {
      grid.within(q, got);
      const auto want = brute_force(pts, q, radius);
      ASSERT_EQ(got, want) << "radius " << radius << " at (" << q.x() << ", " << q.y() << ")";
      non_empty += want.size() > 1;
    }
    EXPECT_GT(non_empty, 10U) << "the data must give the test real neighbours to find";
  }
}

TEST(NeighborGrid, InfiniteRadiusFindsEveryPointAndFarCoordinatesWork) {
  const std::vector<Point2> pts = {{0, 0}, {1e12, -1e12}, {-3e15, 2.0}, {5.0, 5.0}};
  NeighborGrid grid;
  grid.build(pts, std::numeric_limits<double>::infinity());
  std::vector<int> got;
  grid.within({0, 0}, got);
  EXPECT_EQ(got, (std::vector<int>{0, 1, 2, 3}));
  grid.build(pts, 10.0);
  grid.within({1e12 + 3.0, -1e12}, got);
  EXPECT_EQ(got, (std::vector<int>{1}));
  grid.within({-3e15, 2.0}, got);
  EXPECT_EQ(got, (std::vector<int>{2}));
}

}  // namespace
}  // namespace trajfuse
