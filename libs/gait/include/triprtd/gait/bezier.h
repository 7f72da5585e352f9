#pragma once
/// Bézier polynomials on s ∈ [0, 1], the virtual-constraint basis of HZD gaits
/// (Westervelt, Grizzle et al., ch. 6): b(s) = Σ_k α_k C(M,k) sᵏ (1 − s)^(M−k).

#include <array>

#include <Eigen/Core>
#include <Eigen/QR>

namespace triprtd::gait {

/// Value, first and second derivative in s of a vector Bézier polynomial.
template <typename T, int Rows>
struct BezierPoint {
  Eigen::Matrix<T, Rows, 1> value, d_ds, d2_ds2;
};

namespace internal {
// Bernstein basis of degree `degree` at s (degree ≤ 8).
inline std::array<double, 9> Bernstein(int degree, double s) {
  std::array<double, 9> b{};
  std::array<double, 9> binom{};
  binom[0] = 1.0;
  for (int k = 1; k <= degree; ++k) binom[k] = binom[k - 1] * (degree - k + 1) / k;
  for (int k = 0; k <= degree; ++k) {
    double p = binom[k];
    for (int i = 0; i < k; ++i) p *= s;
    for (int i = 0; i < degree - k; ++i) p *= 1.0 - s;
    b[k] = p;
  }
  return b;
}
}  // namespace internal

/// Evaluates b(s), b'(s), b''(s) for coefficients `alpha` (one column per control point,
/// degree = cols − 1, at least 2). Differentiating a Bézier curve differences its control
/// points: b' = M Σ (α_{k+1} − α_k) B_{k,M−1}, b'' = M(M−1) Σ (α_{k+2} − 2α_{k+1} + α_k) B_{k,M−2}.
template <typename T, int Rows, int Cols>
BezierPoint<T, Rows> EvaluateBezier(const Eigen::Matrix<T, Rows, Cols>& alpha, double s) {
  static_assert(Cols >= 3 && Cols <= 9, "Bézier degree must be in [2, 8]");
  const int m = Cols - 1;  // the degree M of the comment above
  const auto b0 = internal::Bernstein(m, s);
  const auto b1 = internal::Bernstein(m - 1, s);
  const auto b2 = internal::Bernstein(m - 2, s);
  BezierPoint<T, Rows> out;
  out.value = alpha.col(0) * b0[0];
  for (int k = 1; k <= m; ++k) out.value += alpha.col(k) * b0[k];
  out.d_ds = (alpha.col(1) - alpha.col(0)) * (m * b1[0]);
  for (int k = 1; k < m; ++k) out.d_ds += (alpha.col(k + 1) - alpha.col(k)) * (m * b1[k]);
  out.d2_ds2 = (alpha.col(2) - 2.0 * alpha.col(1) + alpha.col(0)) * (m * (m - 1) * b2[0]);
  for (int k = 1; k < m - 1; ++k) {
    out.d2_ds2 +=
        (alpha.col(k + 2) - 2.0 * alpha.col(k + 1) + alpha.col(k)) * (m * (m - 1) * b2[k]);
  }
  return out;
}

/// Least-squares Bézier coefficients (Rows × (degree+1)) fitting samples y_i at s_i.
template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> FitBezier(const Eigen::VectorXd& s,
                                            const Eigen::Matrix<double, Rows, Eigen::Dynamic>& y) {
  const int m = Cols - 1;  // the degree M of the comment above
  Eigen::MatrixXd basis(s.size(), Cols);
  for (int i = 0; i < s.size(); ++i) {
    const auto b = internal::Bernstein(m, s[i]);
    for (int k = 0; k <= m; ++k) basis(i, k) = b[k];
  }
  // Solve basis · αᵀ = yᵀ column by column (QR: the Bernstein basis is well conditioned).
  const Eigen::MatrixXd alpha_t = basis.colPivHouseholderQr().solve(y.transpose());
  return alpha_t.transpose();
}

}  // namespace triprtd::gait
