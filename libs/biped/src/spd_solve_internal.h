#pragma once
// Small fixed-size symmetric positive-definite solve for the simulator's hot path.
//
// Why not Eigen's LLT: for a fixed 5×5 it still runs its generic loops with square roots
// and took ~110 ns per factor+solve here, over half of a forward-dynamics evaluation; this
// loop nest has compile-time bounds, so the compiler unrolls it (see BM_SpdSolve_* in
// tests/bench/biped_bench.cc for the side-by-side figures). The result is tested against
// Eigen's LLT in tests/libs/biped/spd_solve_test.cc.

#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace triprtd::biped::internal {

/// Solves H x = b by the square-root-free Cholesky H = L D Lᵀ (unit lower L), reading only
/// the lower triangle of H: one division per column and no square roots, which keeps the
/// serial latency short. Returns false, with x set to NaN so the failure propagates, if H
/// is not numerically positive definite (this includes non-finite entries).
template <int N>
bool SolveSpd(const Eigen::Matrix<double, N, N>& h, const Eigen::Matrix<double, N, 1>& b,
              Eigen::Matrix<double, N, 1>* x) {
  double l[N][N] = {};   // strictly lower part of L
  double ld[N][N] = {};  // L_ik · d_k, reused across rows
  double inv_d[N];
  for (int j = 0; j < N; ++j) {
    double d = h(j, j);
    for (int k = 0; k < j; ++k) d -= ld[j][k] * l[j][k];
    if (!(d > 0.0)) {
      x->setConstant(std::numeric_limits<double>::quiet_NaN());
      return false;
    }
    inv_d[j] = 1.0 / d;
    for (int i = j + 1; i < N; ++i) {
      double s = h(i, j);
      for (int k = 0; k < j; ++k) s -= ld[i][k] * l[j][k];
      ld[i][j] = s;
      l[i][j] = s * inv_d[j];
    }
  }
  double y[N];
  for (int i = 0; i < N; ++i) {  // L y = b
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= l[i][k] * y[k];
    y[i] = s;
  }
  for (int i = N - 1; i >= 0; --i) {  // Lᵀ x = D⁻¹ y
    double s = y[i] * inv_d[i];
    for (int k = i + 1; k < N; ++k) s -= l[k][i] * (*x)[k];
    (*x)[i] = s;
  }
  return true;
}

}  // namespace triprtd::biped::internal
