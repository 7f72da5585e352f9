#pragma once
/// The heel-strike reachable set X_R of the paper's eq. (11) and its split (eq. 14).
///
/// Offline, per joint and parameter subinterval [k_lo, k_hi] (k = m + r κ, κ ∈ [−1, 1]): the
/// fitted relative-angle change at τ = 1 is exactly affine, q̃ = a + b κ, so
///   (cos q̃, sin q̃) = (cos a, sin a) + b(−sin a, cos a) κ − (b²/2)(cos a, sin a) κ² + R,
///   |R_i| ≤ |b|³/6   (Lagrange remainder of the second-order Taylor expansion in κ),
/// and the joint velocity per unit τ at τ = 1 is exactly affine in κ. Human joints use the
/// shared factor κ_h, the prosthetic knee κ_p.
///
/// Online, given q0: each joint set is rotated by q0 (exactly), link rotations are composed
/// along the chain by products (planar rotations multiply like complex numbers), and
///   x = Σ_j (c_sw,j − c_com,j) sin φ_j = p_sw,x − p_com,x,
///   y = Σ_j c_com,j cos φ_j · φ̇_j      = v_com,x per unit τ (the product rule),
/// with c the model's link coefficients of the swing foot and of the mass-weighted COM.

#include <array>
#include <vector>

#include "triprtd/biped/model.h"
#include "triprtd/common/result.h"
#include "triprtd/reach/poly_zonotope.h"
#include "triprtd/stumble/stumble_fits.h"

namespace triprtd::reach {

inline constexpr FactorId kHumanFactor = 1;       ///< κ_h
inline constexpr FactorId kProsthesisFactor = 2;  ///< κ_p

/// A parameter subinterval [lo, hi] ⊆ [0, 1].
struct Subinterval {
  double lo = 0, hi = 1;
  double mid() const { return 0.5 * (lo + hi); }
  double radius() const { return 0.5 * (hi - lo); }
  /// κ ∈ [−1, 1] of k (k must lie in the subinterval).
  double Factor(double k) const { return radius() > 0 ? (k - mid()) / radius() : 0.0; }
  /// Fails (naming `what`) unless 0 ≤ lo ≤ hi ≤ 1 and both are finite.
  Result<void> Check(const char* what) const;
};

/// The i-th of n equal subintervals of [0, 1].
Subinterval UniformSubinterval(int i, int n);

struct JointSet {
  PolyZonotope rotation;  ///< 2-D: (cos q̃, sin q̃) at τ = 1
  PolyZonotope rate;      ///< 1-D: dq̃/dτ at τ = 1
};

/// The heel-strike set of one joint on a subinterval, in factor `id`.
JointSet JointHeelStrikeSet(const stumble::JointVelocityFit& fit, const Subinterval& k,
                            FactorId id);

struct HeelStrikeSet {
  PolyZonotope xr;    ///< X_R ⊂ R² in (κ_h, κ_p) and independent remainders
  PolyZonotope poly;  ///< X_R,poly(κ_p): the monomials in κ_p alone (and the centre)
  Zonotope buffer;    ///< everything else, independent of κ_p
  Subinterval k_h, k_p;

  /// X_R,poly at k_p ∈ K̄p (not κ) and its derivative d/dk_p.
  Eigen::Vector2d PolyAt(double k_p, Eigen::Vector2d* gradient = nullptr) const;
};

/// The largest max_independent the bounded sets hold through a composition (poly_zonotope.h's
/// kMaxIndependent; the library's fits compose at up to 24, measured).
inline constexpr int kMaxComposeIndependent = 16;

struct ComposeSettings {
  int max_dependent = 48;   ///< dependent generators kept per intermediate set, 0..kMaxDependent
  int max_independent = 8;  ///< independent generators kept per intermediate 2-D set,
                            ///< 2..kMaxComposeIndependent
  /// Throws ContractViolation outside those ranges.
  void Validate() const;
};

/// Composes X_R from the five joint sets (human joints in κ_h on `k_h`, the prosthetic knee in
/// κ_p on `k_p`; order: q_h1..q_h4, q_p1) at onset configuration q0. Throws ContractViolation
/// for a non-finite q0 or joint sets in the wrong factors.
HeelStrikeSet ComposeHeelStrikeSet(const biped::BipedModel& model,
                                   const std::array<JointSet, biped::kNq>& joints,
                                   const biped::Vec5& q0, const Subinterval& k_h,
                                   const Subinterval& k_p, const ComposeSettings& settings = {});

/// The joint sets of one step length for (k_h, k_p) subintervals, from its fits.
std::array<JointSet, biped::kNq> JointSetsFor(const stumble::StepLengthFit& fit,
                                              const Subinterval& k_h, const Subinterval& k_p);

/// The offline table: per step length, joint and uniform subinterval, the joint set.
struct ReachTable {
  int subintervals = 10;
  std::vector<double> step_lengths;  ///< [m], one per entry of `sets`
  std::vector<std::array<std::vector<JointSet>, biped::kNq>> sets;  ///< [step][joint][subinterval]
};
/// Builds the table from the fits (human joints in κ_h, the prosthetic knee in κ_p).
ReachTable BuildReachTable(const std::vector<stumble::StepLengthFit>& fits, int subintervals = 10);

/// The onset region the sets are built and tested for: every joint angle of q0 within this of
/// the step length's fitted onset (fit.onset_state.q) [rad]. reach_test and reach.md sample q0
/// in it (110 000 heel strikes, 0 outside X_R); the fits were made from the nominal onset only,
/// so farther off the sets would be a guess, and the planner refuses (CheckOnset).
inline constexpr double kOnsetAngleTolerance = 2.0 * 3.14159265358979323846 / 180.0;

/// The online side: joint sets of every step length on `subintervals` uniform subintervals
/// (precomputed), composed on request. Bad requests are errors, not throws.
class HeelStrikeReach {
 public:
  /// `model` must outlive this.
  HeelStrikeReach(const biped::BipedModel& model, const std::vector<stumble::StepLengthFit>& fits,
                  int subintervals = 10, ComposeSettings settings = {});
  /// From a stored table (the bundle's reach.json); `fits` serve off-grid subintervals. Throws
  /// ContractViolation if the table and the fits disagree in step lengths.
  HeelStrikeReach(const biped::BipedModel& model, std::vector<stumble::StepLengthFit> fits,
                  ReachTable table, ComposeSettings settings = {});
  int step_lengths() const { return static_cast<int>(fits_.size()); }
  const stumble::StepLengthFit& fit(int i) const { return fits_.at(i); }
  /// Fails naming the problem: unknown step-length index, a subinterval outside [0, 1] or
  /// inverted, a non-finite q0. Subintervals on the uniform grid use the precomputed joint
  /// sets; others are computed on the spot (closed form).
  Result<HeelStrikeSet> Compose(int step_length_index, const biped::Vec5& q0,
                                const Subinterval& k_h, const Subinterval& k_p) const;
  /// Fails unless q0 lies in the onset region of the step length (kOnsetAngleTolerance),
  /// naming the joint farthest off and by how much; also for an unknown step length or a
  /// non-finite q0. Compose does not check it (tests compose outside on purpose); the
  /// planner does (online::WorkerCore, experiment::PlanInProcess).
  Result<void> CheckOnset(int step_length_index, const biped::Vec5& q0) const;

 private:
  const biped::BipedModel& model_;
  std::vector<stumble::StepLengthFit> fits_;
  ComposeSettings settings_;
  ReachTable table_;
};

/// Whether `point` (the exact heel-strike coordinates at (k_h, k_p)) lies in X_R with the
/// dependent factors at their true values (the strict test: only the remainders are free),
/// and whether it lies in X_R,poly(κ_p) ⊕ buffer.
struct ContainmentCheck {
  bool in_xr = false;
  bool in_split = false;
};
ContainmentCheck CheckContainment(const HeelStrikeSet& set, double k_h, double k_p,
                                  const Eigen::Vector2d& point);

}  // namespace triprtd::reach
