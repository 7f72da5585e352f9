#include "triprtd/stumble/trajectory_fit.h"

#include <cmath>

#include <Eigen/QR>

#include "triprtd/common/check.h"

namespace triprtd::stumble {
namespace {

using Coeffs = Eigen::Matrix<double, kFitCoefficients, 1>;

void CheckUnit(double value, const char* name) {
  TRIPRTD_THROW_UNLESS(std::isfinite(value) && value >= 0.0 && value <= 1.0,
                       name << " must be in [0, 1], got " << value);
}

// The fit is affine in k, so it extrapolates linearly; the target sets label states a little
// beyond the trials' k ∈ [0, 1] (TargetSetSettings::k_extension). Further than half the range
// the extrapolation means nothing.
void CheckK(double k) {
  TRIPRTD_THROW_UNLESS(std::isfinite(k) && k >= -0.5 && k <= 1.5,
                       "k must be in [-0.5, 1.5] (the fit's [0, 1] extrapolated), got " << k);
}

// Row of the design matrix: 1, k, τ, τ², τ³, τ⁴.
Coeffs Basis(double tau, double k) {
  Coeffs b;
  b << 1.0, k, tau, tau * tau, tau * tau * tau, tau * tau * tau * tau;
  return b;
}

// ∫₀^τ of the τ-polynomial part (a₃ τ + … + a₆ τ⁴ and the constant a₁), and of the k term.
double IntegralWithoutK(const Coeffs& c, double tau) {
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  return c[0] * tau + c[2] * t2 / 2.0 + c[3] * t3 / 3.0 + c[4] * t4 / 4.0 + c[5] * t5 / 5.0;
}

}  // namespace

double JointVelocityFit::Velocity(double tau, double k) const {
  CheckUnit(tau, "tau");
  CheckK(k);
  return Basis(tau, k).dot(tau <= kStumbleEnd ? during : after);
}

std::array<double, 2> JointVelocityFit::PositionAffine(double tau) const {
  CheckUnit(tau, "tau");
  if (tau <= kStumbleEnd) return {IntegralWithoutK(during, tau), during[1] * tau};
  const double p_end = IntegralWithoutK(during, kStumbleEnd);
  const double q_end = during[1] * kStumbleEnd;
  return {p_end + IntegralWithoutK(after, tau) - IntegralWithoutK(after, kStumbleEnd),
          q_end + after[1] * (tau - kStumbleEnd)};
}

double JointVelocityFit::Position(double tau, double k) const {
  CheckK(k);
  const std::array<double, 2> pq = PositionAffine(tau);
  return pq[0] + k * pq[1];
}

Result<JointVelocityFit> FitJointVelocity(const std::vector<VelocitySample>& samples,
                                          const std::vector<DisplacementSample>& displacements) {
  int counts[2] = {0, 0};
  double k_min = 2.0, k_max = -1.0;
  for (const VelocitySample& s : samples) {
    if (!std::isfinite(s.tau) || !std::isfinite(s.k) || !std::isfinite(s.velocity) ||
        !std::isfinite(s.weight) || !(s.weight > 0.0)) {
      return Fail("FitJointVelocity: non-finite sample (tau " + std::to_string(s.tau) + ", k " +
                  std::to_string(s.k) + ", weight " + std::to_string(s.weight) + ")");
    }
    if (s.tau < 0 || s.tau > 1 || s.k < 0 || s.k > 1) {
      return Fail("FitJointVelocity: sample outside [0, 1] (tau " + std::to_string(s.tau) + ", k " +
                  std::to_string(s.k) + ")");
    }
    ++counts[s.tau <= kStumbleEnd ? 0 : 1];
    k_min = std::min(k_min, s.k);
    k_max = std::max(k_max, s.k);
  }
  for (const DisplacementSample& d : displacements) {
    if (!std::isfinite(d.k) || !std::isfinite(d.displacement) || !std::isfinite(d.weight) ||
        !(d.weight > 0.0) || d.k < 0 || d.k > 1) {
      return Fail("FitJointVelocity: bad displacement sample (k " + std::to_string(d.k) +
                  ", weight " + std::to_string(d.weight) + ")");
    }
  }
  if (!(k_max > k_min)) return Fail("FitJointVelocity: the samples need at least two values of k");
  for (int p = 0; p < 2; ++p) {
    if (counts[p] < kFitCoefficients) {
      return Fail(std::string("FitJointVelocity: fewer than 6 samples ") +
                  (p == 0 ? "during the stumble (tau <= 0.5)" : "after it (tau > 0.5)"));
    }
  }
  // Columns: the 6 coefficients of the catch piece, then the 6 of the piece after it.
  const int rows = static_cast<int>(samples.size() + displacements.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(rows, Eigen::Index{2} * kFitCoefficients);
  Eigen::VectorXd y(rows);
  int r = 0;
  for (const VelocitySample& s : samples) {
    const double w = std::sqrt(s.weight);
    a.block<1, kFitCoefficients>(r, s.tau <= kStumbleEnd ? 0 : kFitCoefficients) =
        w * Basis(s.tau, s.k).transpose();
    y[r++] = w * s.velocity;
  }
  // ∫ Basis(τ, k) dτ over [lo, hi].
  auto basis_integral = [](double lo, double hi, double k) {
    Coeffs c;
    c << hi - lo, k * (hi - lo), (hi * hi - lo * lo) / 2, (std::pow(hi, 3) - std::pow(lo, 3)) / 3,
        (std::pow(hi, 4) - std::pow(lo, 4)) / 4, (std::pow(hi, 5) - std::pow(lo, 5)) / 5;
    return c;
  };
  for (const DisplacementSample& d : displacements) {
    const double w = std::sqrt(d.weight);
    a.block<1, kFitCoefficients>(r, 0) = w * basis_integral(0.0, kStumbleEnd, d.k).transpose();
    a.block<1, kFitCoefficients>(r, kFitCoefficients) =
        w * basis_integral(kStumbleEnd, 1.0, d.k).transpose();
    y[r++] = w * d.displacement;
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(y);
  JointVelocityFit fit;
  fit.during = c.head<kFitCoefficients>();
  fit.after = c.tail<kFitCoefficients>();
  return fit;
}

void TimeNormalisation::Validate() const {
  TRIPRTD_THROW_UNLESS(t_onset < t_catch_end && t_catch_end < t_strike,
                       "TimeNormalisation: need t_onset < t_catch_end < t_strike, got "
                           << t_onset << ", " << t_catch_end << ", " << t_strike);
}

double TimeNormalisation::Tau(double t) const {
  Validate();
  if (t <= t_catch_end) return kStumbleEnd * (t - t_onset) / (t_catch_end - t_onset);
  return kStumbleEnd + (1.0 - kStumbleEnd) * (t - t_catch_end) / (t_strike - t_catch_end);
}

double TimeNormalisation::Time(double tau) const {
  Validate();
  if (tau <= kStumbleEnd) return t_onset + tau / kStumbleEnd * (t_catch_end - t_onset);
  return t_catch_end + (tau - kStumbleEnd) / (1.0 - kStumbleEnd) * (t_strike - t_catch_end);
}

double TimeNormalisation::TauRate(double tau) const {
  Validate();
  return tau <= kStumbleEnd ? kStumbleEnd / (t_catch_end - t_onset)
                            : (1.0 - kStumbleEnd) / (t_strike - t_catch_end);
}

}  // namespace triprtd::stumble
