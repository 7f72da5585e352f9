#include "triprtd/targetset/polygon_set.h"

#include <gtest/gtest.h>

#include "triprtd/common/rng.h"

namespace triprtd::targetset {
namespace {

std::vector<Point2> RandomPoints(Rng* rng, int n, double spread) {
  std::vector<Point2> out;
  for (int i = 0; i < n; ++i) {
    out.emplace_back(UniformScalar(rng, -spread, spread), UniformScalar(rng, -spread, spread));
  }
  return out;
}

TEST(PolygonSetTest, HullContainsEveryPointAndIsCounterClockwiseConvex) {
  Rng rng = MakeRng(61);
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<Point2> points = RandomPoints(&rng, 200, 1.0 + trial);
    Result<ConvexPolygon> hull = ConvexHull(points);
    ASSERT_TRUE(hull.has_value()) << hull.error().message;
    for (const Point2& p : points) ASSERT_LE(hull->SignedDistance(p), 1e-12 * (1.0 + trial));
    const auto& v = hull->vertices;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Point2 e1 = v[(i + 1) % v.size()] - v[i];
      const Point2 e2 = v[(i + 2) % v.size()] - v[(i + 1) % v.size()];
      ASSERT_GT(e1.x() * e2.y() - e1.y() * e2.x(), 0.0) << "left turns only (CCW, strictly convex)";
      // Each vertex lies on its two edges' lines and inside all others.
      ASSERT_LE(std::abs(hull->a.row(i).dot(v[i]) - hull->b[i]), 1e-12 * (1.0 + trial));
    }
    EXPECT_GT(hull->Area(), 0.0);
  }
}

TEST(PolygonSetTest, SquareAreaAndContainment) {
  Result<ConvexPolygon> square = ConvexHull({{0, 0}, {2, 0}, {2, 1}, {0, 1}, {1, 0.5}, {1, 0}});
  ASSERT_TRUE(square.has_value());
  EXPECT_EQ(square->vertices.size(), 4u);  // interior and collinear points dropped
  EXPECT_DOUBLE_EQ(square->Area(), 2.0);
  EXPECT_TRUE(square->Contains({1.0, 0.5}));
  EXPECT_TRUE(square->Contains({2.0, 1.0}));  // closed set
  EXPECT_FALSE(square->Contains({2.0 + 1e-9, 0.5}));
  EXPECT_NEAR(square->SignedDistance({1.0, 0.5}), -0.5, 1e-15);
}

TEST(PolygonSetTest, ShrinkExcludesEveryFailureAndStaysInsideTheHull) {
  Rng rng = MakeRng(62);
  int shrunk_sets = 0, total_cuts = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const std::vector<Point2> successes = RandomPoints(&rng, 300, 1.0);
    std::vector<Point2> failures = RandomPoints(&rng, 6, 0.9);  // some land inside the hull
    Result<ConvexPolygon> hull = ConvexHull(successes);
    ASSERT_TRUE(hull.has_value());
    ShrinkReport report;
    Result<ConvexPolygon> shrunk = Shrink(*hull, failures, successes, 1e-3, &report);
    if (!shrunk) continue;  // a failure at the centre can empty the set: reported, not hidden
    ++shrunk_sets;
    total_cuts += report.cuts;
    EXPECT_EQ(report.failures_inside_after, 0);
    for (const Point2& f : failures) ASSERT_FALSE(shrunk->Contains(f));
    // Subset of the hull: sample the shrunk set's vertices and random interior points.
    for (const Point2& v : shrunk->vertices) ASSERT_LE(hull->SignedDistance(v), 1e-12);
    for (int i = 0; i < 1000; ++i) {
      const Point2 p(UniformScalar(&rng, -1, 1), UniformScalar(&rng, -1, 1));
      if (shrunk->Contains(p)) {
        ASSERT_TRUE(hull->Contains(p));
      }
    }
    EXPECT_LE(shrunk->Area(), hull->Area() + 1e-12);
    EXPECT_EQ(report.failures_inside_before > 0, report.cuts > 0);
  }
  EXPECT_GE(shrunk_sets, 25);
  EXPECT_GE(total_cuts, 100);  // the failures really were inside: the cuts were exercised
}

// A failure at (0.5, 0.95) in a 4 × 1 rectangle: the best cut through it takes the corner
// triangle with the failure at its hypotenuse's midpoint, legs 1 × 0.1, area 0.05 (a flat cut
// y ≤ 0.95 takes 0.2). The centroid-direction cut of the first Shrink took about 0.6.
TEST(PolygonSetTest, ShrinkMakesTheCutThatKeepsTheMostArea) {
  Result<ConvexPolygon> rect = ConvexHull({{0, 0}, {4, 0}, {4, 1}, {0, 1}});
  ASSERT_TRUE(rect.has_value());
  ShrinkReport report;
  Result<ConvexPolygon> shrunk = Shrink(*rect, {{0.5, 0.95}}, {}, 1e-6, &report);
  ASSERT_TRUE(shrunk.has_value()) << shrunk.error().message;
  EXPECT_EQ(report.cuts, 1);
  EXPECT_FALSE(shrunk->Contains({0.5, 0.95}));
  EXPECT_GE(shrunk->Area(), 3.94);  // 64 directions: within 0.01 of the best single cut
  EXPECT_LE(shrunk->Area(), 3.95);
}

TEST(PolygonSetTest, DegenerateAndNonFiniteInputIsAnError) {
  EXPECT_FALSE(ConvexHull({{0, 0}, {1, 1}, {2, 2}}).has_value());
  EXPECT_FALSE(ConvexHull({{0, 0}, {1, 0}}).has_value());
  Result<ConvexPolygon> nan = ConvexHull({{0, 0}, {1, 0}, {0, std::nan("")}});
  ASSERT_FALSE(nan.has_value());
  EXPECT_NE(nan.error().message.find("non-finite"), std::string::npos);
}

}  // namespace
}  // namespace triprtd::targetset
