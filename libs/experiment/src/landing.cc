#include "triprtd/experiment/landing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "triprtd/common/check.h"
#include "triprtd/reach/poly_zonotope.h"
#include "triprtd/stumble/trajectory_fit.h"
#include "triprtd/targetset/target_set.h"

namespace triprtd::experiment {
namespace {

using targetset::Point2;

double DistanceToSegment(const Point2& x, const Point2& a, const Point2& b) {
  const Point2 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((x - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (x - (a + t * ab)).norm();
}

}  // namespace

std::optional<Point2> LandingPoint(const biped::BipedModel& model,
                                   const stumble::StumbleOutcome& outcome) {
  if (!outcome.completed_stumble_step) return std::nullopt;
  const double after = outcome.times.strike - outcome.times.release;
  if (!(after > 0.0)) return std::nullopt;  // no swing after the release: no τ to time it by
  const biped::BipedState& x = outcome.pre_impact;
  const biped::Vec5 dq_dtau = x.qd * (after / (1.0 - stumble::kStumbleEnd));
  return targetset::TargetCoordinates(model, x.q, dq_dtau, x.prosthesis_in_stance);
}

double SignedDistance(const std::vector<Point2>& vertices, const Point2& x) {
  TRIPRTD_THROW_UNLESS(!vertices.empty(), "SignedDistance: no vertex");
  Result<targetset::ConvexPolygon> hull = targetset::ConvexHull(vertices);
  // Outside (or a degenerate set): the distance to the nearest edge of the hull's boundary.
  const std::vector<Point2>& ring = hull ? hull->vertices : vertices;
  double outside = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ring.size(); ++i) {
    outside = std::min(outside, DistanceToSegment(x, ring[i], ring[(i + 1) % ring.size()]));
  }
  // Inside a convex polygon the distance to the boundary is the smallest facet slack, which is
  // −(max_i a_i·x − b_i) for unit normals.
  if (hull && hull->Contains(x)) return hull->SignedDistance(x);
  return outside;
}

std::vector<Point2> ReachAtPlan(const reach::HeelStrikeSet& set, double k_p) {
  TRIPRTD_THROW_UNLESS(
      k_p >= set.k_p.lo - 1e-12 && k_p <= set.k_p.hi + 1e-12,
      "ReachAtPlan: k_p " << k_p << " is outside K_p [" << set.k_p.lo << ", " << set.k_p.hi << "]");
  return reach::Vertices2d(reach::ToZonotope(
      reach::SliceAtPoint(set.xr, reach::kProsthesisFactor, set.k_p.Factor(k_p))));
}

Point2 PlannedLanding(const biped::BipedModel& model, const stumble::StepLengthFit& fit,
                      const biped::Vec5& q0, double k_h, double k_p) {
  return targetset::TargetCoordinates(model, q0 + fit.Offset(1.0, k_h, k_p),
                                      fit.VelocityPerTau(1.0, k_h, k_p),
                                      fit.onset_state.prosthesis_in_stance);
}

Landing LocateLanding(const Point2& point, const Point2& planned,
                      const targetset::ConvexPolygon& target,
                      const std::vector<Point2>& reach_vertices) {
  Landing out;
  out.point = point;
  out.planned = planned;
  out.target_distance = SignedDistance(target.vertices, point);
  out.reach_distance = SignedDistance(reach_vertices, point);
  return out;
}

}  // namespace triprtd::experiment
