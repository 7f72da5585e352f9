// The only CGAL translation unit of libs/targetset (CGAL headers are heavy to compile; keep
// them here).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

#include <cmath>
#include <iterator>

#include "triprtd/targetset/polygon_set.h"

namespace triprtd::targetset {

Result<ConvexPolygon> ConvexHull(const std::vector<Point2>& points) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<Kernel::Point_2> in;
  in.reserve(points.size());
  for (const Point2& p : points) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
      return Fail("ConvexHull: non-finite point (" + std::to_string(p.x()) + ", " +
                  std::to_string(p.y()) + ")");
    }
    in.emplace_back(p.x(), p.y());
  }
  std::vector<Kernel::Point_2> hull;
  // Counter-clockwise, extreme points only (collinear boundary points are dropped).
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(hull));
  if (hull.size() < 3) {
    return Fail("ConvexHull: need at least three non-collinear points, got " +
                std::to_string(points.size()) + " point(s) spanning " +
                std::to_string(hull.size()) + " hull vertices");
  }
  std::vector<Point2> vertices;
  vertices.reserve(hull.size());
  for (const Kernel::Point_2& p : hull) vertices.emplace_back(p.x(), p.y());
  return FromVertices(std::move(vertices));
}

}  // namespace triprtd::targetset
