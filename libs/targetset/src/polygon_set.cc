#include "triprtd/targetset/polygon_set.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace triprtd::targetset {
namespace {

double Cross(const Point2& a, const Point2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Vertex centroid is not the area centroid; the area centroid is what "the middle" means here.
Point2 AreaCentroid(const std::vector<Point2>& v) {
  double area2 = 0.0;
  Point2 c = Point2::Zero();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point2& p = v[i];
    const Point2& q = v[(i + 1) % v.size()];
    const double w = Cross(p, q);
    area2 += w;
    c += (p + q) * w;
  }
  return c / (3.0 * area2);
}

// Keeps the part of a convex polygon with n·x ≤ d (one Sutherland–Hodgman pass).
std::vector<Point2> Clip(const std::vector<Point2>& poly, const Point2& n, double d) {
  std::vector<Point2> out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point2& p = poly[i];
    const Point2& q = poly[(i + 1) % poly.size()];
    const double fp = n.dot(p) - d, fq = n.dot(q) - d;
    if (fp <= 0.0) out.push_back(p);
    if ((fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0))
      out.push_back(p + (q - p) * (fp / (fp - fq)));
  }
  return out;
}

}  // namespace

ConvexPolygon FromVertices(std::vector<Point2> vertices) {
  // Drop repeated and collinear vertices (clipping can create both).
  std::vector<Point2> clean;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Point2& prev = vertices[(i + vertices.size() - 1) % vertices.size()];
    const Point2& cur = vertices[i];
    const Point2& next = vertices[(i + 1) % vertices.size()];
    const double scale = std::max({1e-300, (cur - prev).norm(), (next - cur).norm()});
    if ((cur - prev).norm() <= 1e-14 * scale) continue;
    if (std::abs(Cross(cur - prev, next - cur)) <= 1e-14 * scale * scale) continue;
    clean.push_back(cur);
  }
  ConvexPolygon poly;
  poly.vertices = std::move(clean);
  const int m = static_cast<int>(poly.vertices.size());
  poly.a.resize(m, 2);
  poly.b.resize(m);
  for (int i = 0; i < m; ++i) {
    const Point2& p = poly.vertices[i];
    const Point2& q = poly.vertices[(i + 1) % m];
    // Counter-clockwise: the outward normal of edge p→q is (dy, −dx).
    Point2 n(q.y() - p.y(), p.x() - q.x());
    n.normalize();
    poly.a.row(i) = n.transpose();
    poly.b[i] = n.dot(p);
  }
  return poly;
}

double ConvexPolygon::SignedDistance(const Point2& x) const {
  if (b.size() == 0) return std::numeric_limits<double>::infinity();
  return (a * x - b).maxCoeff();
}

double ConvexPolygon::Area() const {
  double area2 = 0.0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    area2 += Cross(vertices[i], vertices[(i + 1) % vertices.size()]);
  }
  return 0.5 * area2;
}

Result<ConvexPolygon> Shrink(const ConvexPolygon& hull, const std::vector<Point2>& failures,
                             const std::vector<Point2>& successes, double margin,
                             ShrinkReport* report) {
  ShrinkReport r;
  std::vector<Point2> poly = hull.vertices;
  for (const Point2& f : failures) r.failures_inside_before += hull.Contains(f) ? 1 : 0;
  // Greedy: each round makes the one cut, over every failure still inside and every candidate
  // direction through it, that keeps the most area. Cutting failures in sample order along the
  // centroid direction (the first version) lost up to 90 % of the hull to a few interior
  // failures; the exact largest failure-free convex subset is a harder problem than needed.
  constexpr int kDirections = 64;
  for (;;) {
    const ConvexPolygon current = FromVertices(poly);
    if (current.vertices.size() < 3) break;
    const Point2 c = AreaCentroid(current.vertices);
    std::vector<Point2> best;
    double best_area = -1.0;
    for (const Point2& f : failures) {
      if (!current.Contains(f)) continue;  // outside: earlier cuts only removed area
      std::vector<Point2> normals;
      if ((f - c).norm() > 1e-15) normals.push_back((f - c).normalized());
      for (int k = 0; k < kDirections; ++k) {
        const double a = 2.0 * M_PI * k / kDirections;
        normals.emplace_back(std::cos(a), std::sin(a));
      }
      for (const Point2& n : normals) {
        std::vector<Point2> cut = Clip(current.vertices, n, n.dot(f) - margin);
        const ConvexPolygon kept = FromVertices(cut);
        const double area = kept.vertices.size() < 3 ? 0.0 : kept.Area();
        if (area > best_area) {
          best_area = area;
          best = std::move(cut);
        }
      }
    }
    if (best_area < 0.0) break;  // no failure inside
    poly = std::move(best);
    ++r.cuts;
  }
  ConvexPolygon out = FromVertices(poly);
  if (out.vertices.size() < 3) return Fail("Shrink: cutting out the failures left an empty set");
  for (const Point2& f : failures) r.failures_inside_after += out.Contains(f) ? 1 : 0;
  for (const Point2& s : successes)
    r.successes_lost += (hull.Contains(s) && !out.Contains(s)) ? 1 : 0;
  if (report != nullptr) *report = r;
  return out;
}

}  // namespace triprtd::targetset
