#pragma once
/// Scalar-generic kinematics and dynamics of BipedModel (see model.h for the math). Included
/// by model.h; not meant to be included on its own.

#include <cmath>

#include "triprtd/biped/model.h"

namespace triprtd::biped {
namespace internal {

/// sin and cos of the five absolute link angles φ = A q.
template <typename T>
struct LinkTrig {
  Eigen::Matrix<T, 5, 1> phi, s, c;
  explicit LinkTrig(const Eigen::Matrix<T, 5, 1>& q) : phi(BipedModel::LinkAnglesT<T>(q)) {
    using std::cos;
    using std::sin;
    for (int j = 0; j < kNumLinks; ++j) {
      s[j] = sin(phi[j]);
      c[j] = cos(phi[j]);
    }
  }
};

/// double: glibc's sincos computes both for about the price of one (a quarter of the
/// simulator's time went to separate sin and cos calls).
template <>
inline LinkTrig<double>::LinkTrig(const Vec5& q) : phi(BipedModel::LinkAnglesT<double>(q)) {
  for (int j = 0; j < kNumLinks; ++j) ::sincos(phi[j], &s[j], &c[j]);
}

/// Σ_j k_j (x_j, y_j) for a point's link coefficients k.
template <typename T>
Eigen::Matrix<T, 2, 1> Combine(const Eigen::Matrix<double, 1, 5>& k,
                               const Eigen::Matrix<T, 5, 1>& x, const Eigen::Matrix<T, 5, 1>& y) {
  Eigen::Matrix<T, 2, 1> out;
  out[0] = k[0] * x[0];
  out[1] = k[0] * y[0];
  for (int j = 1; j < kNumLinks; ++j) {
    out[0] += k[j] * x[j];
    out[1] += k[j] * y[j];
  }
  return out;
}

}  // namespace internal

template <typename T>
Eigen::Matrix<T, 5, 1> BipedModel::LinkAnglesT(const Eigen::Matrix<T, 5, 1>& q) {
  // A q written out (A is a 0/1 cumulative-sum map; a dense 5×5 product costs 3× more).
  Eigen::Matrix<T, 5, 1> phi;
  phi[0] = q[kTorso];
  phi[1] = phi[0] + q[kStanceHip];
  phi[2] = phi[1] + q[kStanceKnee];
  phi[3] = phi[0] + q[kSwingHip];
  phi[4] = phi[3] + q[kSwingKnee];
  return phi;
}

template <typename T>
Eigen::Matrix<T, 2, 1> BipedModel::PositionT(Point point, const Eigen::Matrix<T, 5, 1>& q,
                                             bool prosthesis_in_stance) const {
  const internal::LinkTrig<T> t(q);
  // e(φ) = (sin φ, −cos φ).
  return internal::Combine<T>(coefficients(point, prosthesis_in_stance), t.s,
                              Eigen::Matrix<T, 5, 1>(-t.c));
}

template <typename T>
Eigen::Matrix<T, 2, 5> BipedModel::JacobianT(Point point, const Eigen::Matrix<T, 5, 1>& q,
                                             bool prosthesis_in_stance) const {
  const internal::LinkTrig<T> t(q);
  const Coefficients& k = coefficients(point, prosthesis_in_stance);
  // ∂/∂φ_j of k_j e(φ_j) = k_j e'(φ_j); chain rule through φ = A q.
  Eigen::Matrix<T, 2, 5> d_dphi;
  for (int j = 0; j < kNumLinks; ++j) {
    d_dphi(0, j) = k[j] * t.c[j];
    d_dphi(1, j) = k[j] * t.s[j];
  }
  return d_dphi * LinkAngleMap().template cast<T>();
}

template <typename T>
Eigen::Matrix<T, 2, 1> BipedModel::VelocityT(Point point, const Eigen::Matrix<T, 5, 1>& q,
                                             const Eigen::Matrix<T, 5, 1>& qd,
                                             bool prosthesis_in_stance) const {
  const internal::LinkTrig<T> t(q);
  const Eigen::Matrix<T, 5, 1> w = LinkAnglesT<T>(qd);
  // Σ_j c_j e'(φ_j) φ̇_j with e'(φ) = (cos φ, sin φ).
  return internal::Combine<T>(coefficients(point, prosthesis_in_stance),
                              Eigen::Matrix<T, 5, 1>(t.c.cwiseProduct(w)),
                              Eigen::Matrix<T, 5, 1>(t.s.cwiseProduct(w)));
}

template <typename T>
Eigen::Matrix<T, 2, 1> BipedModel::JacobianDotTimesVelocityT(Point point,
                                                             const Eigen::Matrix<T, 5, 1>& q,
                                                             const Eigen::Matrix<T, 5, 1>& qd,
                                                             bool prosthesis_in_stance) const {
  const internal::LinkTrig<T> t(q);
  const Eigen::Matrix<T, 5, 1> w = LinkAnglesT<T>(qd);
  const Eigen::Matrix<T, 5, 1> w2 = w.cwiseProduct(w);
  // e''(φ) = −e(φ): J̇q̇ = −Σ_j c_j φ̇_j² e(φ_j) = Σ_j c_j φ̇_j² (−sin φ_j, cos φ_j).
  return internal::Combine<T>(coefficients(point, prosthesis_in_stance),
                              Eigen::Matrix<T, 5, 1>(-t.s.cwiseProduct(w2)),
                              Eigen::Matrix<T, 5, 1>(t.c.cwiseProduct(w2)));
}

template <typename T>
BipedModel::LinkSpaceTerms<T> BipedModel::LinkSpaceDynamicsT(const Eigen::Matrix<T, 5, 1>& q,
                                                             const Eigen::Matrix<T, 5, 1>& qd,
                                                             bool prosthesis_in_stance) const {
  const int flag = prosthesis_in_stance ? 1 : 0;
  const internal::LinkTrig<T> t(q);
  const Mat5& mc = mass_coupling_[flag];
  const Eigen::Matrix<T, 5, 1> w = LinkAnglesT<T>(qd);
  // H = cos(φ_j − φ_k) ∘ Mc + diag(I) and c_φ = −(sin(φ_k − φ_j) ∘ Mc) φ̇², each pair once
  // (the cosine term is symmetric, the sine term antisymmetric).
  LinkSpaceTerms<T> out;
  out.coriolis.setZero();
  for (int j = 0; j < kNumLinks; ++j) {
    out.inertia(j, j) = T(mc(j, j) + link_inertias_[flag][j]);
    for (int k = 0; k < j; ++k) {
      out.inertia(j, k) = (t.c[j] * t.c[k] + t.s[j] * t.s[k]) * mc(j, k);
      out.inertia(k, j) = out.inertia(j, k);
      const T sin_kj = (t.c[j] * t.s[k] - t.s[j] * t.c[k]) * mc(j, k);  // sin(φ_k − φ_j) Mc_jk
      out.coriolis[j] -= sin_kj * w[k] * w[k];
      out.coriolis[k] += sin_kj * w[j] * w[j];
    }
    out.gravity[j] = params_.gravity * mass_moment_[flag][j] * t.s[j];
  }
  return out;
}

template <typename T>
DynamicsTermsT<T> BipedModel::DynamicsT(const Eigen::Matrix<T, 5, 1>& q,
                                        const Eigen::Matrix<T, 5, 1>& qd,
                                        bool prosthesis_in_stance) const {
  const LinkSpaceTerms<T> link = LinkSpaceDynamicsT<T>(q, qd, prosthesis_in_stance);
  const Eigen::Matrix<T, 5, 5> a = LinkAngleMap().template cast<T>();
  DynamicsTermsT<T> out;
  out.mass_matrix = a.transpose() * link.inertia * a;
  out.coriolis = a.transpose() * link.coriolis;
  out.gravity = a.transpose() * link.gravity;
  return out;
}

}  // namespace triprtd::biped
