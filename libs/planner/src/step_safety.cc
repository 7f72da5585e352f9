#include "triprtd/planner/step_safety.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "triprtd/common/check.h"

namespace triprtd::planner {
namespace {

constexpr int kDegree = 5;  // positions: the integral of eq. (9)'s degree-4 velocity
using Monomials = std::array<double, kDegree + 1>;  // in τ, lowest first

// Rounding in the shifted coefficients is ~1e-16 relative; this pads every spread for it.
constexpr double kRoundingPad = 1e-12;

// f(m + h) = Σ d_n hⁿ (exact for a polynomial), so f ∈ d_0 ± Σ_{n≥1} |d_n| rⁿ on |h| ≤ r.
StepSafety::Taylor RangeOf(const Monomials& c, double m, double r) {
  Monomials d = c;  // repeated synthetic division by (τ − m): the Taylor coefficients at m
  for (int k = 0; k <= kDegree; ++k) {
    for (int j = kDegree - 1; j >= k; --j) d[j] += m * d[j + 1];
  }
  double beyond_linear = 0.0, rn = r, scale = std::abs(d[0]) + std::abs(d[1]);
  for (int n = 2; n <= kDegree; ++n) {
    rn *= r;
    beyond_linear += std::abs(d[n]) * rn;
    scale += std::abs(d[n]);
  }
  const double pad = kRoundingPad * (1.0 + scale);
  return {d[0], std::abs(d[1]) * r + beyond_linear + pad, d[1] * r, beyond_linear + pad};
}

Monomials Derivative(const Monomials& c) {
  Monomials d{};
  for (int n = 1; n <= kDegree; ++n) d[n - 1] = n * c[n];
  return d;
}

double Evaluate(const Monomials& c, double tau) {
  double v = 0.0;
  for (int n = kDegree; n >= 0; --n) v = v * tau + c[n];
  return v;
}

// P and Q of q̃ = P(τ) + k Q(τ) on one piece of the fit, as monomials in τ.
std::array<Monomials, 2> PieceMonomials(const stumble::JointVelocityFit& fit, int piece) {
  // ∫ of (c0 + c2 τ + c3 τ² + c4 τ³ + c5 τ⁴) and of c1, from 0.
  auto integral = [](const Eigen::Matrix<double, stumble::kFitCoefficients, 1>& c) {
    return std::array<Monomials, 2>{Monomials{0.0, c[0], c[2] / 2, c[3] / 3, c[4] / 4, c[5] / 5},
                                    Monomials{0.0, c[1], 0, 0, 0, 0}};
  };
  if (piece == 0) return integral(fit.during);
  std::array<Monomials, 2> pq = integral(fit.after);
  // Continuous at τ = 0.5: shift the after piece's integral onto the catch piece's end.
  const std::array<Monomials, 2> during = integral(fit.during);
  for (int i = 0; i < 2; ++i) {
    pq[i][0] += Evaluate(during[i], stumble::kStumbleEnd) - Evaluate(pq[i], stumble::kStumbleEnd);
  }
  return pq;
}

// [*lo, *hi] ∩ {k ≥ 0 : a + b k ≤ 0} (lo > hi: empty).
void Cut(double a, double b, double* lo, double* hi) {
  if (b > 0.0) {
    *hi = std::min(*hi, -a / b);
  } else if (b < 0.0) {
    *lo = std::max(*lo, -a / b);
  } else if (a > 0.0) {
    *lo = 1.0;
    *hi = 0.0;
  }
}

// A term of the foot's position: w·g(α + δ) with g = sin or cos, δ = βh κh + βp κp + βτ η + ε,
// |ε| ≤ e, expanded to second order: u0 + u1 δ + u2 δ² + R, |R| ≤ |w| |δ|³/6.
struct LinkTerm {
  double u0, u1, u2, w;
};

// An interval [lo, hi] accumulated from signed pieces.
struct Spread {
  double lo = 0, hi = 0;
  void AddSymmetric(double r) {
    lo -= std::abs(r);
    hi += std::abs(r);
  }
  void AddBetween(double a, double b) {  // a value between a and b
    lo += std::min(a, b);
    hi += std::max(a, b);
  }
};

}  // namespace

Result<SafetyRequest> ParseSafetyRequest(const std::string& text, const SafetyRequest& automatic) {
  if (text == "auto") return automatic;
  SafetyRequest out{false, false, false};
  if (text == "none") return out;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    if (item == "knee") {
      out.knee_limits = true;
    } else if (item == "ground") {
      out.ground_clearance = true;
    } else if (item == "obstacle") {
      out.obstacle_clearance = true;
    } else {
      return Fail("'" + item + "' is not one of auto, none, knee, ground, obstacle");
    }
    begin = end + 1;
  }
  return out;
}

void StepSafetySettings::Validate() const {
  TRIPRTD_THROW_UNLESS(knee_slices >= 2 && knee_slices <= kMaxSlices && knee_slices % 2 == 0,
                       "StepSafetySettings.knee_slices must be even and in [2, "
                           << kMaxSlices << "], got " << knee_slices);
  TRIPRTD_THROW_UNLESS(clearance_slices >= 1 && clearance_slices <= kMaxSlices,
                       "StepSafetySettings.clearance_slices must be in [1, "
                           << kMaxSlices << "], got " << clearance_slices);
  TRIPRTD_THROW_UNLESS(
      std::isfinite(clearance_end) && clearance_end > stumble::kStumbleEnd && clearance_end <= 1.0,
      "StepSafetySettings.clearance_end must be in (0.5, 1], got " << clearance_end);
  TRIPRTD_THROW_UNLESS(
      std::isfinite(ground_clearance) && ground_clearance >= 0.0,
      "StepSafetySettings.ground_clearance must be finite and >= 0 m, got " << ground_clearance);
}

StepSafety::SliceData SliceOf(const stumble::JointVelocityFit& fit, double tau_lo, double tau_hi) {
  TRIPRTD_THROW_UNLESS(
      0.0 <= tau_lo && tau_lo < tau_hi && tau_hi <= 1.0 &&
          (tau_hi <= stumble::kStumbleEnd || tau_lo >= stumble::kStumbleEnd),
      "SliceOf: [" << tau_lo << ", " << tau_hi << "] is not a slice of one piece of [0, 1]");
  StepSafety::SliceData s;
  s.tau_lo = tau_lo;
  s.tau_hi = tau_hi;
  s.piece = tau_hi <= stumble::kStumbleEnd ? 0 : 1;
  const std::array<Monomials, 2> pq = PieceMonomials(fit, s.piece);
  const double m = 0.5 * (tau_lo + tau_hi), r = 0.5 * (tau_hi - tau_lo);
  s.p = RangeOf(pq[0], m, r);
  s.q = RangeOf(pq[1], m, r);
  s.dp = RangeOf(Derivative(pq[0]), m, r);
  s.dq = RangeOf(Derivative(pq[1]), m, r);
  return s;
}

StepSafety::StepSafety(const biped::BipedModel& model,
                       const std::vector<stumble::StepLengthFit>& fits,
                       const tracking::KneeEnvelope& limits,
                       std::vector<ObstacleGeometry> obstacles, StepSafetySettings settings)
    : model_(model),
      fits_(fits),
      limits_(limits),
      obstacles_(std::move(obstacles)),
      settings_(settings) {
  settings_.Validate();
  limits_.Validate();
  TRIPRTD_THROW_UNLESS(
      obstacles_.empty() || obstacles_.size() == fits_.size(),
      "StepSafety: " << obstacles_.size() << " obstacles for " << fits_.size() << " step lengths");
  for (const ObstacleGeometry& o : obstacles_) {
    TRIPRTD_THROW_UNLESS(
        std::isfinite(o.height_above_toe) && o.height_above_toe > 0.0,
        "StepSafety: obstacle height_above_toe must be > 0 m, got " << o.height_above_toe);
    TRIPRTD_THROW_UNLESS(std::isfinite(o.lift_time) && o.lift_time >= 0.0,
                         "StepSafety: obstacle lift_time must be >= 0 s, got " << o.lift_time);
  }
  const int nk = settings_.knee_slices, nc = settings_.clearance_slices;
  for (const stumble::StepLengthFit& fit : fits_) {
    for (double k : {0.0, 1.0}) {
      TRIPRTD_THROW_UNLESS(
          fit.catch_duration(k) > 0.0 && fit.after_duration(k) > 0.0,
          "StepSafety: step length " << fit.step_length << " m has a non-positive fitted duration");
    }
    std::vector<SliceData> knee;
    knee.reserve(static_cast<size_t>(nk));
    for (int i = 0; i < nk; ++i) {
      knee.push_back(SliceOf(fit.joints[biped::kStanceKnee], static_cast<double>(i) / nk,
                             static_cast<double>(i + 1) / nk));
    }
    knee_.push_back(std::move(knee));
    std::vector<std::array<SliceData, biped::kNq>> foot;
    foot.reserve(static_cast<size_t>(nc));
    const double span = settings_.clearance_end - stumble::kStumbleEnd;
    for (int i = 0; i < nc; ++i) {
      std::array<SliceData, biped::kNq> joints;
      for (int j = 0; j < biped::kNq; ++j) {
        joints[j] = SliceOf(fit.joints[j], stumble::kStumbleEnd + span * i / nc,
                            stumble::kStumbleEnd + span * (i + 1) / nc);
      }
      foot.push_back(joints);
    }
    foot_.push_back(std::move(foot));
  }
}

Result<SafetyRows> StepSafety::Rows(int step, const biped::Vec5& q0, const reach::Subinterval& k_h,
                                    const reach::Subinterval& k_p,
                                    const SafetyRequest& request) const {
  if (step < 0 || step >= static_cast<int>(fits_.size())) {
    return Fail("step safety: step length index " + std::to_string(step) + " is not in [0, " +
                std::to_string(fits_.size()) + ")");
  }
  if (!q0.allFinite()) return Fail("step safety: q0 is not finite");
  for (const auto& [interval, name] : {std::pair{k_h, "K_h"}, std::pair{k_p, "K_p"}}) {
    if (Result<void> ok = interval.Check(name); !ok) return Fail(ok.error().message);
  }
  if (request.obstacle_clearance && !has_obstacle()) {
    return Fail(
        "obstacle_clearance: the bundle's trip has no obstacle (its catch holds the foot by "
        "torque), so there is no face to clear");
  }
  const stumble::StepLengthFit& fit = fits_[step];
  SafetyRows out;
  if (request.knee_limits) {
    out.knee = true;
    out.k_lo = k_p.lo;
    out.k_hi = k_p.hi;
    // dτ/dt per piece, largest over K̄h (the durations are affine in k_h).
    const double rate[2] = {
        stumble::kStumbleEnd / std::min(fit.catch_duration(k_h.lo), fit.catch_duration(k_h.hi)),
        stumble::kStumbleEnd / std::min(fit.after_duration(k_h.lo), fit.after_duration(k_h.hi))};
    const double q0_lo = std::min(q0[biped::kStanceKnee], fit.onset_state.q[biped::kStanceKnee]);
    const double q0_hi = std::max(q0[biped::kStanceKnee], fit.onset_state.q[biped::kStanceKnee]);
    for (const SliceData& s : knee_[step]) {
      const double rmax = limits_.rate_max / rate[s.piece];
      // q ≤ q_max and q ≥ q_min over the slice, for k ≥ 0.
      Cut(q0_hi + s.p.value + s.p.spread - limits_.q_max, s.q.value + s.q.spread, &out.k_lo,
          &out.k_hi);
      Cut(limits_.q_min - (q0_lo + s.p.value - s.p.spread), -(s.q.value - s.q.spread), &out.k_lo,
          &out.k_hi);
      // |dq/dτ| ≤ rate_max / (dτ/dt).
      Cut(s.dp.value + s.dp.spread - rmax, s.dq.value + s.dq.spread, &out.k_lo, &out.k_hi);
      Cut(-rmax - (s.dp.value - s.dp.spread), -(s.dq.value - s.dq.spread), &out.k_lo, &out.k_hi);
    }
  }
  if (!request.ground_clearance && !request.obstacle_clearance) return out;

  const biped::Mat5& a = biped::BipedModel::LinkAngleMap();
  const Eigen::Matrix<double, 1, biped::kNumLinks> c =
      model_.PointCoefficients(biped::Point::kSwingFoot, true);
  const biped::Vec2 toe = model_.Position(biped::Point::kSwingFoot, q0, true);
  // The lift ends lift_time after the release: τ = 0.5 + 0.5 lift_time / after_duration(k_h),
  // latest at the shorter duration's end of K̄h.
  const double lift_end =
      has_obstacle() ? stumble::kStumbleEnd +
                           stumble::kStumbleEnd * obstacles_[step].lift_time /
                               std::min(fit.after_duration(k_h.lo), fit.after_duration(k_h.hi))
                     : 1.0;
  for (const std::array<SliceData, biped::kNq>& joints : foot_[step]) {
    // Per joint: q̃ = a_j + b_j κ + g_j η + ε_j, |ε_j| ≤ e_j, with κ the joint's factor (κ_h for
    // the human, κ_p for the knee) and η ∈ [−1, 1] the position in the slice, τ = m + r η
    // (shared by every joint, so the motion within the slice keeps its direction).
    biped::Vec5 centre, gain, slope, e;
    for (int j = 0; j < biped::kNq; ++j) {
      const reach::Subinterval& k = j == biped::kStanceKnee ? k_p : k_h;
      const SliceData& s = joints[j];
      centre[j] = q0[j] + s.p.value + k.mid() * s.q.value;
      gain[j] = k.radius() * s.q.value;
      slope[j] = s.p.slope + k.mid() * s.q.slope;
      e[j] = s.p.beyond_linear + k.hi * s.q.beyond_linear + k.radius() * std::abs(s.q.slope);
    }
    // Link angles φ_l = α_l + βh κ_h + βp κ_p + βτ η + Σ_j A_lj ε_j.
    double y_poly[3] = {0, 0, 0}, x_poly[3] = {0, 0, 0};
    double y_lin_h = 0, x_lin_h = 0, y_lin_t = 0, x_lin_t = 0;
    biped::Vec5 y_lin_e = biped::Vec5::Zero(), x_lin_e = biped::Vec5::Zero();
    Spread y_w, x_w;
    for (int l = 0; l < biped::kNumLinks; ++l) {
      double alpha = 0, bh = 0, bp = 0, bt = 0, el = 0;
      for (int j = 0; j < biped::kNq; ++j) {
        alpha += a(l, j) * centre[j];
        (j == biped::kStanceKnee ? bp : bh) += a(l, j) * gain[j];
        bt += a(l, j) * slope[j];
        el += std::abs(a(l, j)) * e[j];
      }
      const double sn = std::sin(alpha), cs = std::cos(alpha);
      // y = −c cos φ, x = c sin φ.
      const LinkTerm yt{-c[l] * cs, c[l] * sn, c[l] * cs / 2, c[l]};
      const LinkTerm xt{c[l] * sn, c[l] * cs, -c[l] * sn / 2, c[l]};
      for (auto [t, poly, lin_h, lin_t, lin_e, w] :
           {std::tuple{yt, y_poly, &y_lin_h, &y_lin_t, &y_lin_e, &y_w},
            std::tuple{xt, x_poly, &x_lin_h, &x_lin_t, &x_lin_e, &x_w}}) {
        poly[0] += t.u0;
        poly[1] += t.u1 * bp;
        poly[2] += t.u2 * bp * bp;
        *lin_h += t.u1 * bh;
        *lin_t += t.u1 * bt;
        for (int j = 0; j < biped::kNq; ++j) (*lin_e)[j] += t.u1 * a(l, j);
        // u2 (δ² − βp² κp²): the squares in [0, 1]·β², the products symmetric.
        w->AddBetween(0.0, t.u2 * bh * bh);
        w->AddBetween(0.0, t.u2 * bt * bt);
        w->AddBetween(0.0, t.u2 * el * el);
        w->AddSymmetric(2 * t.u2 * (bh * bp));
        w->AddSymmetric(2 * t.u2 * (bh * bt));
        w->AddSymmetric(2 * t.u2 * (bp * bt));
        w->AddSymmetric(2 * t.u2 * (std::abs(bh) + std::abs(bp) + std::abs(bt)) * el);
        const double d = std::abs(bh) + std::abs(bp) + std::abs(bt) + el;
        w->AddSymmetric(std::abs(t.w) * d * d * d / 6);
      }
    }
    for (auto [lin_h, lin_t, lin_e, w] : {std::tuple{y_lin_h, y_lin_t, &y_lin_e, &y_w},
                                          std::tuple{x_lin_h, x_lin_t, &x_lin_e, &x_w}}) {
      w->AddSymmetric(lin_h);
      w->AddSymmetric(lin_t);
      for (int j = 0; j < biped::kNq; ++j) w->AddSymmetric((*lin_e)[j] * e[j]);
    }
    ClearanceSlice slice;
    slice.tau_lo = joints[0].tau_lo;
    slice.tau_hi = joints[0].tau_hi;
    slice.lower = {y_poly[0] + y_w.lo, y_poly[1], y_poly[2]};
    slice.upper = {y_poly[0] + y_w.hi, y_poly[1], y_poly[2]};
    Spread x_range = x_w;
    x_range.AddSymmetric(x_poly[1]);
    x_range.AddBetween(0.0, x_poly[2]);
    slice.x_lo = x_poly[0] + x_range.lo;
    slice.x_hi = x_poly[0] + x_range.hi;
    // At the face's plane after the lift (until then the toe is on the face, held by it): the
    // foot must be above its top there, so it crosses the face above it.
    slice.over_obstacle = request.obstacle_clearance && slice.tau_lo >= lift_end &&
                          slice.x_lo <= toe.x() && slice.x_hi >= toe.x();
    if (!request.ground_clearance && !slice.over_obstacle) continue;
    slice.required = request.ground_clearance ? settings_.ground_clearance
                                              : -std::numeric_limits<double>::infinity();
    if (slice.over_obstacle) {
      slice.required = std::max(slice.required, toe.y() + obstacles_[step].height_above_toe);
    }
    out.clearance.push_back(slice);
  }
  return out;
}

}  // namespace triprtd::planner
