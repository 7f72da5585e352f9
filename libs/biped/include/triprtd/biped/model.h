#pragma once
/// Kinematics and single-support dynamics of the planar 5-link biped, stance foot pinned.
///
/// Every point of interest is a fixed combination P(q) = Σ_j c_Pj e(φ_j) of the link unit
/// vectors e(φ) = (sin φ, −cos φ), where the absolute link angles φ = A q are linear in q.
/// That gives closed forms for the Jacobians (J = E' diag(c) A), J̇q̇ = −E diag(c) (Aq̇)²,
/// and the Lagrangian terms
///   M(q)   = Aᵀ (cos(φ_j − φ_k) ∘ Mc + diag(I)) A,
///   C(q,q̇)q̇ = −Aᵀ (sin(φ_k − φ_j) ∘ Mc) (Aq̇)²,
///   G(q)   = Aᵀ (g · mc ∘ sin φ),
/// with the constant Mc = Σ_i m_i c_i c_iᵀ and mc = Σ_i m_i c_i over the link COMs.
/// Positions are relative to the stance foot, y up, ground at y = 0.

#include <array>

#include "triprtd/biped/params.h"
#include "triprtd/biped/state.h"

namespace triprtd::biped {

/// The five links, in the column order of the link-angle map A.
enum class Link : int { kTorso = 0, kStanceFemur, kStanceTibia, kSwingFemur, kSwingTibia };
inline constexpr int kNumLinks = 5;

/// Named points.
enum class Point : int {
  kStanceFoot = 0,
  kStanceKnee,
  kHip,
  kHead,  ///< top of the torso
  kSwingKnee,
  kSwingFoot,
  kTorsoCom,
  kStanceFemurCom,
  kStanceTibiaCom,
  kSwingFemurCom,
  kSwingTibiaCom,
  kCom,  ///< whole-body centre of mass
};
inline constexpr int kNumPoints = 12;

/// Point of the COM of `link`.
Point LinkCom(Link link);

/// Mass matrix, bias and gravity at one state, computed together (they share the trigonometry).
/// `T` is double, or an automatic-differentiation scalar for exact derivatives.
template <typename T>
struct DynamicsTermsT {
  Eigen::Matrix<T, 5, 5> mass_matrix;  ///< M(q) [kg·m²]
  Eigen::Matrix<T, 5, 1> coriolis;     ///< C(q, q̇) q̇ [N·m]
  Eigen::Matrix<T, 5, 1> gravity;      ///< G(q) [N·m]
};
using DynamicsTerms = DynamicsTermsT<double>;

/// Immutable model (Pinocchio-style): parameters plus precomputed coefficient tables.
/// Every query is a const function of (q, q̇, prosthesis flag) that does not allocate.
class BipedModel {
 public:
  /// Throws ContractViolation if `params` is invalid (the message names the field).
  explicit BipedModel(BipedParams params);

  const BipedParams& params() const { return params_; }
  double total_mass() const { return total_mass_; }
  double link_mass(Link link, bool prosthesis_in_stance) const;
  double link_inertia(Link link, bool prosthesis_in_stance) const;
  /// Leg length (femur + tibia) [m].
  double leg_length() const { return params_.femur.length + params_.tibia.length; }

  /// Link-angle map A: φ = A q (absolute link angles; legs from the downward vertical).
  static const Mat5& LinkAngleMap();
  /// A⁻¹ (A is unimodular: relative angles are differences of link angles).
  static const Mat5& InverseLinkAngleMap();
  static Vec5 LinkAngles(const Vec5& q);

  // ---- kinematics (relative to the stance foot) ----
  /// Every point is Σ_j c_j e(φ_j) with e(φ) = (sin φ, −cos φ) and φ = A q the link angles;
  /// this returns the row c (per link, in the order of Link) — what set-based kinematics
  /// (the reachable sets) compose.
  Eigen::Matrix<double, 1, kNumLinks> PointCoefficients(Point point,
                                                        bool prosthesis_in_stance) const {
    return coefficients(point, prosthesis_in_stance);
  }
  Vec2 Position(Point point, const Vec5& q, bool prosthesis_in_stance) const;
  Mat2x5 Jacobian(Point point, const Vec5& q, bool prosthesis_in_stance) const;
  /// J̇(q, q̇) q̇ of the point [m/s²].
  Vec2 JacobianDotTimesVelocity(Point point, const Vec5& q, const Vec5& qd,
                                bool prosthesis_in_stance) const;
  Vec2 Velocity(Point point, const Vec5& q, const Vec5& qd, bool prosthesis_in_stance) const {
    return Jacobian(point, q, prosthesis_in_stance) * qd;
  }
  /// All points at once (for drawing and logging).
  std::array<Vec2, kNumPoints> AllPositions(const Vec5& q, bool prosthesis_in_stance) const;

  // ---- dynamics: M q̈ + C q̇ + G = B u ----
  DynamicsTerms Dynamics(const Vec5& q, const Vec5& qd, bool prosthesis_in_stance) const;
  Mat5 MassMatrix(const Vec5& q, bool prosthesis_in_stance) const;
  Vec5 CoriolisTimesVelocity(const Vec5& q, const Vec5& qd, bool prosthesis_in_stance) const;
  Vec5 Gravity(const Vec5& q, bool prosthesis_in_stance) const;
  /// B: torques act on the four relative joint angles; the torso is unactuated.
  static Eigen::Matrix<double, 5, 4> InputMatrix();

  /// q̈ = M⁻¹ (B u − C q̇ − G).
  Vec5 ForwardDynamics(const Vec5& q, const Vec5& qd, const Torques& u,
                       bool prosthesis_in_stance) const;
  /// Generalized forces M q̈ + C q̇ + G that produce q̈ (equals B u for a consistent q̈).
  Vec5 InverseDynamics(const Vec5& q, const Vec5& qd, const Vec5& qdd,
                       bool prosthesis_in_stance) const;
  /// Ground reaction force on the stance foot, (tangential, normal) [N], from
  /// F = m_total (a_com − g).
  Vec2 StanceGroundReaction(const Vec5& q, const Vec5& qd, const Vec5& qdd,
                            bool prosthesis_in_stance) const;

  /// Hip and swing-foot positions and the stance ground reaction from one evaluation of the
  /// trigonometry: what the simulator checks at every accepted integrator step.
  struct SupportCheck {
    Vec2 hip;
    Vec2 swing_foot;
    Vec2 ground_reaction;  ///< (tangential, normal) [N]
  };
  SupportCheck EvaluateSupport(const Vec5& q, const Vec5& qd, const Vec5& qdd,
                               bool prosthesis_in_stance) const;

  // ---- scalar-generic forms (model_scalar.h) ----
  // The same closed forms for any Eigen scalar T (double, Eigen::AutoDiffScalar): the gait
  // optimiser differentiates through them exactly. The double members above call these.
  template <typename T>
  static Eigen::Matrix<T, 5, 1> LinkAnglesT(const Eigen::Matrix<T, 5, 1>& q);
  template <typename T>
  Eigen::Matrix<T, 2, 1> PositionT(Point point, const Eigen::Matrix<T, 5, 1>& q,
                                   bool prosthesis_in_stance) const;
  template <typename T>
  Eigen::Matrix<T, 2, 5> JacobianT(Point point, const Eigen::Matrix<T, 5, 1>& q,
                                   bool prosthesis_in_stance) const;
  /// J(q) q̇ without forming J.
  template <typename T>
  Eigen::Matrix<T, 2, 1> VelocityT(Point point, const Eigen::Matrix<T, 5, 1>& q,
                                   const Eigen::Matrix<T, 5, 1>& qd,
                                   bool prosthesis_in_stance) const;
  template <typename T>
  Eigen::Matrix<T, 2, 1> JacobianDotTimesVelocityT(Point point, const Eigen::Matrix<T, 5, 1>& q,
                                                   const Eigen::Matrix<T, 5, 1>& qd,
                                                   bool prosthesis_in_stance) const;
  template <typename T>
  DynamicsTermsT<T> DynamicsT(const Eigen::Matrix<T, 5, 1>& q, const Eigen::Matrix<T, 5, 1>& qd,
                              bool prosthesis_in_stance) const;

  // ---- energy and momentum ----
  double KineticEnergy(const Vec5& q, const Vec5& qd, bool prosthesis_in_stance) const;
  /// Potential energy with the ground (stance foot height) as reference [J].
  double PotentialEnergy(const Vec5& q, bool prosthesis_in_stance) const;
  double TotalEnergy(const BipedState& x) const;

 private:
  using Coefficients = Eigen::Matrix<double, 1, kNumLinks>;
  // The dynamics in link-angle space: M = Aᵀ H A, C q̇ = Aᵀ c_φ, G = Aᵀ g_φ.
  template <typename T>
  struct LinkSpaceTerms {
    Eigen::Matrix<T, 5, 5> inertia;   // H (full, symmetric)
    Eigen::Matrix<T, 5, 1> coriolis;  // c_φ
    Eigen::Matrix<T, 5, 1> gravity;   // g_φ
  };
  template <typename T>
  LinkSpaceTerms<T> LinkSpaceDynamicsT(const Eigen::Matrix<T, 5, 1>& q,
                                       const Eigen::Matrix<T, 5, 1>& qd,
                                       bool prosthesis_in_stance) const;

  const Coefficients& coefficients(Point point, bool prosthesis_in_stance) const {
    return coefficients_[prosthesis_in_stance ? 1 : 0][static_cast<int>(point)];
  }

  BipedParams params_;
  double total_mass_ = 0.0;
  // [flag][point]: coefficients c_P of the link unit vectors.
  std::array<std::array<Coefficients, kNumPoints>, 2> coefficients_{};
  // [flag]: Mc = Σ m_i c_i c_iᵀ, mc = Σ m_i c_i, link inertias.
  std::array<Mat5, 2> mass_coupling_{};
  std::array<Eigen::Matrix<double, 5, 1>, 2> mass_moment_{};
  std::array<Eigen::Matrix<double, 5, 1>, 2> link_inertias_{};
  std::array<Eigen::Matrix<double, 5, 1>, 2> link_masses_{};
};

}  // namespace triprtd::biped

#include "triprtd/biped/model_scalar.h"  // IWYU pragma: export
