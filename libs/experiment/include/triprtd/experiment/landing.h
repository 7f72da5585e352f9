#pragma once
/// Where a trial's stumble step actually landed, against the sets its plan was made with. The
/// paper's theorem is about the desired trajectory (the fit at k_h, k_p*): its heel strike lies
/// in X_R(k_p*; K̄h) ⊂ X_T. A trial tracks that trajectory with a sampled-data knee controller
/// and a human that is not the fit, so its heel strike can lie elsewhere; this measures where.
///
/// The point is in X_T's coordinates (targetset::TargetCoordinates: p_sw,x − p_com,x [m] and
/// v_com,x per unit τ [m]), with τ timed by the trial's own catch, release and strike — the
/// normalisation the fits were made with (stumble/trajectory_fit.h): on the piece after the
/// release, dτ/dt = (1 − kStumbleEnd) / (t_strike − t_release).

#include <optional>

#include "triprtd/biped/model.h"
#include "triprtd/reach/heel_strike_set.h"
#include "triprtd/stumble/toe_catch.h"
#include "triprtd/targetset/polygon_set.h"

namespace triprtd::experiment {

/// The stumble step's heel strike in X_T's coordinates; nullopt when the stumble step did not
/// end in a heel strike (a fall during the catch or the swing).
std::optional<targetset::Point2> LandingPoint(const biped::BipedModel& model,
                                              const stumble::StumbleOutcome& outcome);

/// Signed Euclidean distance from `x` to the convex polygon with these vertices: minus the
/// distance to the boundary inside, the distance to the polygon outside [units of x]. Fewer
/// than three non-collinear vertices (a degenerate set) give the distance to their hull,
/// never negative. Throws ContractViolation for no vertex.
double SignedDistance(const std::vector<targetset::Point2>& vertices, const targetset::Point2& x);

/// The vertices of X_R(k_p; K̄h): the set's X_R sliced at k_p (over every k_h of its K̄h and
/// every remainder), counter-clockwise. `k_p` must lie in set.k_p.
std::vector<targetset::Point2> ReachAtPlan(const reach::HeelStrikeSet& set, double k_p);

/// The desired trajectory's heel strike: the fit at (k_h, k_p) from q0 at τ = 1, the point
/// X_R encloses (reach/heel_strike_set.h).
targetset::Point2 PlannedLanding(const biped::BipedModel& model, const stumble::StepLengthFit& fit,
                                 const biped::Vec5& q0, double k_h, double k_p);

struct Landing {
  targetset::Point2 point = targetset::Point2::Zero();
  targetset::Point2 planned = targetset::Point2::Zero();  ///< PlannedLanding at the trial's k_h
  double target_distance = 0;                             ///< signed, to X_T (< 0 inside)
  double reach_distance = 0;  ///< signed, to X_R(k_p*; K̄h) (< 0 inside)
  bool in_target() const { return target_distance <= 0.0; }
  bool in_reach() const { return reach_distance <= 0.0; }
};

/// `point` against X_T (`target`) and X_R(k_p*; K̄h) (`reach_vertices`, from ReachAtPlan);
/// `planned` is kept beside it.
Landing LocateLanding(const targetset::Point2& point, const targetset::Point2& planned,
                      const targetset::ConvexPolygon& target,
                      const std::vector<targetset::Point2>& reach_vertices);

}  // namespace triprtd::experiment
