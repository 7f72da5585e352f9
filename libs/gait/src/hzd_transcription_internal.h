#pragma once
// The HZD gait transcription, generic in the scalar so one code path gives values (double)
// and exact first derivatives (Eigen::AutoDiffScalar) for Ipopt.
//
// Decision vector z (18): θ⁻, Bézier columns α₂…α₅ (column-major, 4 each), ζ⁻ = θ̇⁻²/2.
// α₀ and α₁ are not free: impact invariance fixes them (Westervelt et al. §6.3):
//   α₀ = P α₅ (the relabel of the pre-impact posture),
//   α₁ = α₀ + (Δθ/M) w_a / δ, with w = R Δ_q̇(q⁻) ∂q/∂θ(θ⁻) the post-impact velocity per unit
//   θ̇⁻ and δ = ∂θ/∂q · w, so that the post-impact velocity lies on the constraint surface.
// On the surface q = Φ(θ), q̇ = Φ'θ̇, the torso row of the dynamics gives θ̈ = a(θ) θ̇² + g(θ),
// i.e. dζ/dθ = 2 a ζ + g, integrated over s ∈ [0, 1] by RK4 from ζ⁺ = δ² ζ⁻.

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "triprtd/biped/impact.h"
#include "triprtd/biped/model.h"
#include "triprtd/gait/bezier.h"
#include "triprtd/gait/gait.h"
#include "triprtd/gait/gait_design.h"
#include "triprtd/gait/gait_optimizer.h"

namespace triprtd::gait::internal {

inline constexpr int kNumDecision = 18;

/// The decision vector of a guess: θ⁻, α₂…α₅ (column-major), ζ⁻.
inline Eigen::Matrix<double, kNumDecision, 1> PackDecision(const GaitGuess& guess) {
  Eigen::Matrix<double, kNumDecision, 1> z;
  z[0] = guess.theta_minus;
  for (int c = 2; c <= kBezierDegree; ++c) z.segment<4>(1 + 4 * (c - 2)) = guess.alpha.col(c);
  z[kNumDecision - 1] = guess.zeta_minus;
  return z;
}

template <typename T>
using Vec5T = Eigen::Matrix<T, 5, 1>;
template <typename T>
using Vec4T = Eigen::Matrix<T, 4, 1>;
template <typename T>
using AlphaT = Eigen::Matrix<T, 4, kBezierDegree + 1>;

// Kinds of constraint rows; their bounds are set by ConstraintBounds().
enum class Row { kEqualZero, kAtMostZero, kAtLeastZero, kTorque };

template <typename T>
struct Transcription {
  T cost{};
  std::vector<T> rows;
  std::vector<Row> kinds;
  // For building the Gait (double only is meaningful):
  AlphaT<T> alpha;
  T theta_plus{}, theta_minus{}, zeta_minus{}, zeta_plus{}, multiplier{}, step_time{};
  std::vector<Vec4T<T>> torques;  // at the grid nodes

  void Add(const T& value, Row kind) {
    rows.push_back(value);
    kinds.push_back(kind);
  }
};

// The surface Φ at normalised phase s: q, ∂q/∂θ, ∂²q/∂θ².
template <typename T>
void Surface(const AlphaT<T>& alpha, const T& theta_plus, const T& span, double s, Vec5T<T>* q,
             Vec5T<T>* dq, Vec5T<T>* ddq) {
  const BezierPoint<T, 4> b = EvaluateBezier<T, 4, kBezierDegree + 1>(alpha, s);
  const T theta = theta_plus + span * s;
  const Vec4T<T> d1 = b.d_ds / span;
  const Vec4T<T> d2 = b.d2_ds2 / (span * span);
  (*q) << -theta - b.value[0] - 0.5 * b.value[3], b.value;
  (*dq) << -1.0 - d1[0] - 0.5 * d1[3], d1;
  (*ddq) << -d2[0] - 0.5 * d2[3], d2;
}

// Zero-dynamics coefficients and the pieces needed for torques at one phase point.
template <typename T>
struct ZeroDynamicsPoint {
  Vec5T<T> q, dq, ddq;
  biped::DynamicsTermsT<T> dyn;  // M(q), C(q, Φ')Φ', G(q)
  T a{}, g{};                    // θ̈ = a θ̇² + g
};

template <typename T>
ZeroDynamicsPoint<T> EvaluateZeroDynamics(const biped::BipedModel& model, const AlphaT<T>& alpha,
                                          const T& theta_plus, const T& span, double s) {
  ZeroDynamicsPoint<T> p;
  Surface<T>(alpha, theta_plus, span, s, &p.q, &p.dq, &p.ddq);
  p.dyn = model.DynamicsT<T>(p.q, p.dq, true);
  const T m0_dq = p.dyn.mass_matrix.row(0).dot(p.dq);
  const T m0_ddq = p.dyn.mass_matrix.row(0).dot(p.ddq);
  p.a = -(m0_ddq + p.dyn.coriolis[0]) / m0_dq;
  p.g = -p.dyn.gravity[0] / m0_dq;
  return p;
}

template <typename T>
Transcription<T> Transcribe(const biped::BipedModel& model, const GaitDesign& design,
                            const Eigen::Matrix<T, kNumDecision, 1>& z) {
  using std::abs;
  using std::sqrt;
  Transcription<T> out;
  const int n = design.grid_intervals;
  const T& theta_minus = z[0];
  AlphaT<T> alpha;
  for (int c = 2; c <= kBezierDegree; ++c) alpha.col(c) = z.template segment<4>(1 + 4 * (c - 2));
  const T& zeta_minus = z[kNumDecision - 1];
  const Vec4T<T> a5 = alpha.col(kBezierDegree);
  const Vec4T<T> a4 = alpha.col(kBezierDegree - 1);

  // θ⁺ is the swing-leg angle just before impact (it becomes the stance leg).
  const T theta_plus = theta_minus + a5[0] + 0.5 * a5[3] - a5[1] - 0.5 * a5[2];
  const T span = theta_minus - theta_plus;

  // Pre-impact posture and velocity per unit θ̇⁻ (needs only α₄, α₅).
  Vec5T<T> q_minus, dq_minus;
  {
    const Vec4T<T> d1 = (a5 - a4) * (double(kBezierDegree)) / span;
    q_minus << -theta_minus - a5[0] - 0.5 * a5[3], a5;
    dq_minus << -1.0 - d1[0] - 0.5 * d1[3], d1;
  }
  const biped::ImpactVelocityT<T> impact =
      biped::ImpactVelocityMap<T>(model, q_minus, dq_minus, true);
  const Vec5T<T> w =
      biped::RelabelMatrix().template cast<T>() * impact.qe_dot_plus.template head<5>();
  const T delta = -w[0] - w[1] - 0.5 * w[4];  // θ̇⁺ per unit θ̇⁻
  alpha.col(0) << a5[1], a5[0], a5[3], a5[2];
  alpha.col(1) = alpha.col(0) + w.template tail<4>() * (span / (double(kBezierDegree) * delta));

  // ζ along the step by RK4 on dζ/ds = Δθ (2 a ζ + g), and the homogeneous multiplier.
  const double h = 1.0 / n;
  std::vector<ZeroDynamicsPoint<T>> nodes, mids;
  nodes.reserve(n + 1);
  mids.reserve(n);
  for (int i = 0; i <= n; ++i)
    nodes.push_back(EvaluateZeroDynamics<T>(model, alpha, theta_plus, span, i * h));
  for (int i = 0; i < n; ++i)
    mids.push_back(EvaluateZeroDynamics<T>(model, alpha, theta_plus, span, (i + 0.5) * h));
  auto f = [&](const ZeroDynamicsPoint<T>& p, const T& zeta, bool homogeneous) -> T {
    const T forcing = homogeneous ? T(0.0) : p.g;
    return span * (2.0 * p.a * zeta + forcing);
  };
  std::vector<T> zeta(n + 1);
  const T zeta_plus = delta * delta * zeta_minus;
  zeta[0] = zeta_plus;
  T phi_h = T(1.0);
  for (int i = 0; i < n; ++i) {
    for (int pass = 0; pass < 2; ++pass) {
      const bool homogeneous = pass == 1;
      const T y = homogeneous ? phi_h : zeta[i];
      const T k1 = f(nodes[i], y, homogeneous);
      const T k2 = f(mids[i], y + 0.5 * h * k1, homogeneous);
      const T k3 = f(mids[i], y + 0.5 * h * k2, homogeneous);
      const T k4 = f(nodes[i + 1], y + h * k3, homogeneous);
      const T next = y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      if (homogeneous)
        phi_h = next;
      else
        zeta[i + 1] = next;
    }
  }

  // Periodicity, touchdown and step length.
  out.Add(zeta[n] - zeta_minus, Row::kEqualZero);
  const Eigen::Matrix<T, 2, 1> foot = model.PositionT<T>(biped::Point::kSwingFoot, q_minus, true);
  out.Add(foot[1], Row::kEqualZero);
  out.Add(foot[0] - design.step_length, Row::kEqualZero);

  // Impact admissibility (per unit θ̇⁻, the signs are those of the real impact).
  const double mu = design.friction_coefficient * design.friction_margin;
  out.Add(impact.impulse[1] - 1e-3, Row::kAtLeastZero);
  out.Add(impact.impulse[0] - mu * impact.impulse[1], Row::kAtMostZero);
  out.Add(-impact.impulse[0] - mu * impact.impulse[1], Row::kAtMostZero);
  out.Add(impact.qe_dot_plus[6] - 1e-3, Row::kAtLeastZero);  // old stance foot lifts off
  out.Add(delta - 0.1, Row::kAtLeastZero);
  const T multiplier = delta * delta * phi_h;
  out.Add(multiplier - design.max_zero_dynamics_multiplier, Row::kAtMostZero);

  // Along the step: torques, GRF, θ̇, clearance, knees not hyperextended; cost ∫‖u‖² dt.
  const double total_mass = model.total_mass();
  T cost = T(0.0), step_time = T(0.0);
  std::vector<T> integrand(n + 1);
  out.torques.resize(n + 1);
  for (int i = 0; i <= n; ++i) {
    const ZeroDynamicsPoint<T>& p = nodes[i];
    const double s = i * h;
    const T zeta_i = zeta[i];
    out.Add(zeta_i - 0.5 * design.min_phase_rate * design.min_phase_rate, Row::kAtLeastZero);
    const T zeta_floor = zeta_i > 1e-12 ? zeta_i : T(1e-12);  // keeps sqrt and 1/θ̇ finite
    const T theta_dot = sqrt(T(2.0 * zeta_floor));
    const T theta_ddot = 2.0 * p.a * zeta_i + p.g;
    const Vec5T<T> qd = p.dq * theta_dot;
    const Vec5T<T> qdd = p.dq * theta_ddot + p.ddq * (2.0 * zeta_i);
    const Vec5T<T> tau = p.dyn.mass_matrix * qdd + p.dyn.coriolis * (2.0 * zeta_i) + p.dyn.gravity;
    const Vec4T<T> u = tau.template tail<4>();
    out.torques[i] = u;
    for (int j = 0; j < 4; ++j) out.Add(u[j], Row::kTorque);
    const Eigen::Matrix<T, 2, 1> a_com =
        model.VelocityT<T>(biped::Point::kCom, p.q, qdd, true) +
        model.JacobianDotTimesVelocityT<T>(biped::Point::kCom, p.q, qd, true);
    const T ft = total_mass * a_com[0];
    const T fn = total_mass * (a_com[1] + model.params().gravity);
    out.Add(fn - design.min_normal_force, Row::kAtLeastZero);
    out.Add(ft - mu * fn, Row::kAtMostZero);
    out.Add(-ft - mu * fn, Row::kAtMostZero);
    if (i > 0 && i < n) {
      const T height = model.PositionT<T>(biped::Point::kSwingFoot, p.q, true)[1];
      out.Add(height - design.clearance * 4.0 * s * (1.0 - s), Row::kAtLeastZero);
    }
    out.Add(p.q[biped::kSwingKnee], Row::kAtMostZero);
    out.Add(p.q[biped::kStanceKnee], Row::kAtMostZero);
    integrand[i] = u.squaredNorm() / theta_dot;  // ‖u‖² dt/dθ
  }
  const T dtheta = span * h;
  for (int i = 0; i < n; ++i) {
    cost += 0.5 * (integrand[i] + integrand[i + 1]) * dtheta;
    const T td0 = sqrt(T(2.0 * (zeta[i] > 1e-12 ? zeta[i] : T(1e-12))));
    const T td1 = sqrt(T(2.0 * (zeta[i + 1] > 1e-12 ? zeta[i + 1] : T(1e-12))));
    step_time += 0.5 * (1.0 / td0 + 1.0 / td1) * dtheta;
  }
  out.cost = cost / design.step_length;
  out.alpha = alpha;
  out.theta_plus = theta_plus;
  out.theta_minus = theta_minus;
  out.zeta_minus = zeta_minus;
  out.zeta_plus = zeta_plus;
  out.multiplier = multiplier;
  out.step_time = step_time;
  return out;
}

/// The gait a (double) transcription describes.
inline Gait GaitFromTranscription(const GaitDesign& design, const Transcription<double>& t) {
  Gait gait;
  gait.step_length = design.step_length;
  gait.alpha = t.alpha;
  gait.theta_plus = t.theta_plus;
  gait.theta_minus = t.theta_minus;
  gait.zeta_minus = t.zeta_minus;
  gait.zeta_plus = t.zeta_plus;
  gait.zero_dynamics_multiplier = t.multiplier;
  gait.cost = t.cost;
  gait.step_time = t.step_time;
  gait.feedforward.assign(t.torques.begin(), t.torques.end());
  return gait;
}

}  // namespace triprtd::gait::internal
