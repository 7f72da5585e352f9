#include "triprtd/gait/gait.h"

#include <algorithm>
#include <cmath>

#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"
#include "triprtd/gait/bezier.h"

namespace triprtd::gait {

GaitReference Gait::ReferenceAt(double theta) const {
  const double span = theta_minus - theta_plus;
  TRIPRTD_THROW_UNLESS(
      span > 0, "Gait::ReferenceAt: θ⁻ (" << theta_minus << ") <= θ⁺ (" << theta_plus << ")");
  GaitReference out;
  out.s = (theta - theta_plus) / span;
  const BezierPoint<double, 4> b = EvaluateBezier<double, 4, kBezierDegree + 1>(alpha, out.s);
  const biped::Vec4 d1 = b.d_ds / span;
  const biped::Vec4 d2 = b.d2_ds2 / (span * span);
  // q_h1 = −θ − q_h2 − q_p1/2 (θ's definition), so its θ-derivatives follow.
  out.q << -theta - b.value[0] - 0.5 * b.value[3], b.value;
  out.dq_dtheta << -1.0 - d1[0] - 0.5 * d1[3], d1;
  out.d2q_dtheta2 << -d2[0] - 0.5 * d2[3], d2;
  return out;
}

biped::Torques Gait::FeedforwardAt(double s) const {
  if (feedforward.empty()) return biped::Torques::Zero();
  if (feedforward.size() == 1) return feedforward.front();
  const double x = std::clamp(s, 0.0, 1.0) * static_cast<double>(feedforward.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(x), feedforward.size() - 2);
  const double f = x - static_cast<double>(i);
  return (1.0 - f) * feedforward[i] + f * feedforward[i + 1];
}

biped::BipedState Gait::FixedPoint() const {
  const GaitReference r = ReferenceAt(theta_plus);
  biped::BipedState x;
  x.q = r.q;
  x.qd = r.dq_dtheta * std::sqrt(2.0 * zeta_plus);
  x.prosthesis_in_stance = true;
  return x;
}

}  // namespace triprtd::gait
