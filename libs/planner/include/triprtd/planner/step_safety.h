#pragma once
/// Safety over the whole stumble step (DESIGN.md §4), certified like X_R ⊆ X_T: the prosthetic
/// knee inside the tracker's envelope for every τ ∈ [0, 1], and the swing foot above the ground
/// (and above the obstacle's top wherever it may cross the face's plane) from the release to
/// clearance_end, for every k_h ∈ K̄h and the chosen k_p.
///
/// Continuous τ by slices: on a slice [m − r, m + r] every fitted position is a polynomial in τ
/// (degree 5, the integral of eq. 9), so its Taylor expansion at m is exact and
///   |f(τ) − f(m)| ≤ Σ_{n≥1} |f⁽ⁿ⁾(m)/n!| rⁿ
/// bounds the motion inside the slice: nothing between two slices is left unchecked.
///
/// Knee limits: q_p(τ) = q0_p + P(τ) + k_p Q(τ), dq_p/dt = (P'(τ) + k_p Q'(τ))·dτ/dt with
/// dτ/dt = 0.5 / duration(k_h) on each piece (largest at an end of K̄h: the durations are
/// affine in k_h). On each slice every limit is affine in k_p ≥ 0, so the k_p that meet all
/// of them form one interval — the exact solver intersects its feasible set with it, Ipopt
/// takes it as the variable's bounds.
///
/// Clearance: on each slice a joint's angle is a + b κ + g η + e — κ its parameter factor, η the
/// position in the slice (below), |e| bounded by the Taylor terms beyond first order; the link
/// angles φ = A(q0 + q̃) are sums of joint angles (a planar chain), so they are affine in
/// (κ_h, κ_p, η) plus remainders, exactly; the foot's height
/// y = −Σ_l c_l cos φ_l by a second-order Taylor expansion in the deviations with a Lagrange
/// remainder (|R| ≤ |δ|³/6) is y_poly(κ_p) + w, a quadratic in κ_p plus an interval. Each slice
/// gives one row h − y_poly(κ_p) − w_lo < 0 [m] (h: the ground clearance, or the obstacle's
/// top), appended to X_T's rows. The position within the slice is a third shared factor η
/// (τ = m + r η) to first order, so the motion inside a slice keeps its direction through the
/// chain; only the Taylor terms beyond it are independent.
///
/// The obstacle is a thin vertical face (biped/toe_obstacle.h): the foot may cross its plane
/// only above its top. Until the lift ends (lift_time after the release, the latest over K̄h)
/// the toe is on the face, held by it; after that every slice whose foot range reaches the
/// face's plane must keep the foot above the top.
///
/// The landing itself (the last part of the step, τ > clearance_end) is the heel-strike set's:
/// the foot reaches the ground there by design.

#include <string>
#include <vector>

#include <boost/container/static_vector.hpp>

#include "triprtd/biped/model.h"
#include "triprtd/common/result.h"
#include "triprtd/reach/heel_strike_set.h"
#include "triprtd/stumble/stumble_fits.h"
#include "triprtd/tracking/knee_tracker.h"

namespace triprtd::planner {

inline constexpr int kMaxSlices = 64;  ///< τ-slices per constraint a subproblem holds

struct StepSafetySettings {
  int knee_slices = 64;           ///< over τ ∈ [0, 1], even (τ = 0.5 on an edge), 2..kMaxSlices
  int clearance_slices = 24;      ///< over [0.5, clearance_end], 1..kMaxSlices
  double clearance_end = 0.95;    ///< last τ of the clearance, in (0.5, 1]
  double ground_clearance = 0.0;  ///< height the foot keeps above the ground [m], >= 0
  /// Throws ContractViolation naming the bad field.
  void Validate() const;
};

/// Which constraints a subproblem certifies (PlanRequest's flags, on by default; the obstacle's
/// only where the trip has one, which StepSafety::DefaultRequest knows).
struct SafetyRequest {
  bool knee_limits = true;
  bool ground_clearance = true;
  bool obstacle_clearance = false;
  bool any() const { return knee_limits || ground_clearance || obstacle_clearance; }
};

/// "auto" (→ `automatic`), "none", or a comma list of knee, ground, obstacle (the flags of the
/// services and tools); fails naming the unknown item.
Result<SafetyRequest> ParseSafetyRequest(const std::string& text, const SafetyRequest& automatic);
inline constexpr const char* kSafetyRequestHelp =
    "Constraints over the whole step certified with the heel strike: auto (every one the "
    "bundle has data for), none, or a comma list of knee (the tracker's envelope), ground and "
    "obstacle (the swing foot's clearance)";

/// One clearance slice online: the enclosure of the foot's height, the height it must keep.
struct ClearanceSlice {
  double tau_lo = 0, tau_hi = 0;
  double required = 0;         ///< [m]: the ground clearance, or the obstacle's top
  bool over_obstacle = false;  ///< the foot may be at the face's plane here, after the lift
  /// lower(κ_p) ≤ y ≤ upper(κ_p) (coefficients of 1, κ_p, κ_p²) for every τ in the slice and
  /// k_h ∈ K̄h: the foot height's reachable set on the slice.
  std::array<double, 3> lower{}, upper{};
  double x_lo = 0, x_hi = 0;  ///< the foot's horizontal range over the slice [m]
};

/// The constraints of one subproblem.
struct SafetyRows {
  bool knee = false;          ///< the knee limits apply
  double k_lo = 0, k_hi = 1;  ///< k_p ∈ [k_lo, k_hi] ∩ K̄p meets them (empty if lo > hi)
  boost::container::static_vector<ClearanceSlice, kMaxSlices> clearance;
  bool knee_empty() const { return knee && !(k_lo <= k_hi); }
};

/// The trip's obstacle at one step length (stumble/toe_catch.h): a vertical face at the toe at
/// onset, and the human's lift of the toe up it after the release.
struct ObstacleGeometry {
  double height_above_toe = 0;  ///< the face's top above the toe at onset [m], > 0
  double lift_time = 0;         ///< the toe is on the face until this long after release [s]
};

class StepSafety {
 public:
  /// Precomputes the slices' Taylor data from each step length's fit. `obstacles`: the trip's
  /// obstacle per step length (empty: none). `model` must outlive this. Throws
  /// ContractViolation for bad settings or limits (naming the field), obstacles that are not
  /// one per step length or have a bad field, or a non-positive fitted duration.
  StepSafety(const biped::BipedModel& model, const std::vector<stumble::StepLengthFit>& fits,
             const tracking::KneeEnvelope& limits, std::vector<ObstacleGeometry> obstacles,
             StepSafetySettings settings = {});

  /// The constraints for (K̄h, K̄p) at onset q0. The knee limits hold for the trajectory
  /// started at q0's knee angle and at the fit's onset angle alike (the tracker checks a
  /// command before it knows the measured onset, then follows it anchored there). Fails naming
  /// the problem: an unknown step length, a non-finite q0, a bad subinterval, the obstacle's
  /// clearance asked of a trip without an obstacle.
  Result<SafetyRows> Rows(int step, const biped::Vec5& q0, const reach::Subinterval& k_h,
                          const reach::Subinterval& k_p, const SafetyRequest& request) const;

  const tracking::KneeEnvelope& limits() const { return limits_; }
  const StepSafetySettings& settings() const { return settings_; }
  bool has_obstacle() const { return !obstacles_.empty(); }
  const std::vector<ObstacleGeometry>& obstacles() const { return obstacles_; }
  /// Every constraint this trip has data for.
  SafetyRequest DefaultRequest() const { return {true, true, has_obstacle()}; }

  /// One position's Taylor data on a slice τ = m + r η, η ∈ [−1, 1]: f(τ) ∈ value ± spread,
  /// and f(τ) ∈ value + slope η ± beyond_linear.
  struct Taylor {
    double value = 0, spread = 0, slope = 0, beyond_linear = 0;
  };
  /// Per slice, for one joint: P and Q of q̃ = P + k Q, and (knee only) P' and Q'.
  struct SliceData {
    double tau_lo = 0, tau_hi = 0;
    int piece = 0;  ///< 0: the catch (τ ≤ 0.5), 1: after
    Taylor p, q, dp, dq;
  };

 private:
  const biped::BipedModel& model_;
  std::vector<stumble::StepLengthFit> fits_;
  tracking::KneeEnvelope limits_;
  std::vector<ObstacleGeometry> obstacles_;
  StepSafetySettings settings_;
  std::vector<std::vector<SliceData>> knee_;                          ///< [step][slice]
  std::vector<std::vector<std::array<SliceData, biped::kNq>>> foot_;  ///< [step][slice][joint]
};

/// The slice data of one joint's fit on [tau_lo, tau_hi] (inside one piece). Exposed for tests.
StepSafety::SliceData SliceOf(const stumble::JointVelocityFit& fit, double tau_lo, double tau_hi);

}  // namespace triprtd::planner
