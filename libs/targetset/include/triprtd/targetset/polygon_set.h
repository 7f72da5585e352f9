#pragma once
/// Convex polygonal target sets in the plane (the paper's X_T, Section III-C): the convex hull
/// of successful samples, in H-representation (A x ≤ b, unit-norm rows) and V-representation
/// (counter-clockwise vertices), with an exact shrink that excludes failed samples.

#include <vector>

#include <Eigen/Core>

#include "triprtd/common/result.h"

namespace triprtd::targetset {

using Point2 = Eigen::Vector2d;

struct ConvexPolygon {
  std::vector<Point2> vertices;  ///< counter-clockwise, no repeated or collinear vertices
  Eigen::Matrix<double, Eigen::Dynamic, 2> a;  ///< outward unit normals, one row per edge
  Eigen::VectorXd b;                           ///< offsets: a_i · x ≤ b_i inside

  /// a_i · x − b_i maximised over i: < 0 strictly inside, 0 on the boundary [same units as x].
  double SignedDistance(const Point2& x) const;
  bool Contains(const Point2& x) const { return SignedDistance(x) <= 0.0; }
  double Area() const;
};

/// The convex hull of `points` (CGAL's convex_hull_2, exact predicates). Fails with fewer than
/// three non-collinear points, or on a non-finite point.
Result<ConvexPolygon> ConvexHull(const std::vector<Point2>& points);

/// What Shrink did.
struct ShrinkReport {
  int failures_inside_before = 0;
  int failures_inside_after = 0;
  int cuts = 0;
  int successes_lost = 0;  ///< successes no longer inside after the cuts
};

/// Excludes every failed sample from `hull` by half-plane cuts n·x ≤ n·f − margin through a
/// failure f, so f ends at least `margin` outside. Greedy: each cut is the one, over the
/// failures still inside and 64 directions (plus the one from the centroid) through each, that
/// keeps the most area. Cuts only remove area, so failures already outside stay outside; the
/// result is convex and contains no failure. `successes` are only counted (for the report).
Result<ConvexPolygon> Shrink(const ConvexPolygon& hull, const std::vector<Point2>& failures,
                             const std::vector<Point2>& successes, double margin,
                             ShrinkReport* report);

/// Builds a polygon from counter-clockwise vertices (computes the H-representation).
ConvexPolygon FromVertices(std::vector<Point2> vertices);

}  // namespace triprtd::targetset
