#include "triprtd/targetset/target_set.h"

#include <cmath>
#include <sstream>

#include "triprtd/biped/hybrid_simulator.h"
#include "triprtd/biped/impact.h"
#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"
#include "triprtd/tracking/knee_tracker.h"

namespace triprtd::targetset {

using biped::Point;

Point2 TargetCoordinates(const biped::BipedModel& model, const biped::Vec5& q,
                         const biped::Vec5& dq_dtau, bool prosthesis_in_stance) {
  const double foot_x = model.Position(Point::kSwingFoot, q, prosthesis_in_stance).x();
  const double com_x = model.Position(Point::kCom, q, prosthesis_in_stance).x();
  const double com_rate = (model.Jacobian(Point::kCom, q, prosthesis_in_stance) * dq_dtau).x();
  return {foot_x - com_x, com_rate};
}

void TargetSetSettings::Validate() const {
  TRIPRTD_THROW_UNLESS(grid >= 2 && grid <= 201, "TargetSetSettings.grid must be in [2, 201]");
  TRIPRTD_THROW_UNLESS(steps_after >= 1, "TargetSetSettings.steps_after must be >= 1");
  TRIPRTD_THROW_UNLESS(convergence_tolerance > 0,
                       "TargetSetSettings.convergence_tolerance must be > 0");
  TRIPRTD_THROW_UNLESS(shrink_margin >= 0, "TargetSetSettings.shrink_margin must be >= 0");
  TRIPRTD_THROW_UNLESS(subintervals >= 1, "TargetSetSettings.subintervals must be >= 1");
  TRIPRTD_THROW_UNLESS(k_extension >= 0.0 && k_extension <= 0.5,
                       "TargetSetSettings.k_extension must be in [0, 0.5], got " << k_extension);
  if (check_stumble_step) toe_catch.Validate();
  nominal.Validate();
}

LabelledSample LabelSample(const biped::BipedModel& model, const gait::Gait& gait,
                           const stumble::StepLengthFit& fit, double k_h, double k_p,
                           const TargetSetSettings& settings) {
  const double k_min = -settings.k_extension - 1e-12, k_max = 1.0 + settings.k_extension + 1e-12;
  TRIPRTD_THROW_UNLESS(std::isfinite(k_h) && k_h >= k_min && k_h <= k_max,
                       "k_h must be in [" << k_min << ", " << k_max << "], got " << k_h);
  TRIPRTD_THROW_UNLESS(std::isfinite(k_p) && k_p >= k_min && k_p <= k_max,
                       "k_p must be in [" << k_min << ", " << k_max << "], got " << k_p);
  LabelledSample out;
  out.k_h = k_h;
  out.k_p = k_p;
  biped::BipedState pre = fit.StateAt(1.0, k_h, k_p);
  out.point =
      TargetCoordinates(model, pre.q, fit.VelocityPerTau(1.0, k_h, k_p), pre.prosthesis_in_stance);

  // Put the swing foot on the ground by the swing knee (Newton on the height).
  const double knee_before = pre.q[biped::kSwingKnee];
  for (int i = 0; i < 30; ++i) {
    const double h = biped::SwingFootHeight(model, pre.q, pre.prosthesis_in_stance);
    if (std::abs(h) < 1e-12) break;
    const double dh =
        model.Jacobian(Point::kSwingFoot, pre.q, pre.prosthesis_in_stance)(1, biped::kSwingKnee);
    if (std::abs(dh) < 1e-9) break;
    pre.q[biped::kSwingKnee] -= h / dh;
  }
  out.knee_correction = pre.q[biped::kSwingKnee] - knee_before;
  const double h = biped::SwingFootHeight(model, pre.q, pre.prosthesis_in_stance);
  const double foot_x = model.Position(Point::kSwingFoot, pre.q, pre.prosthesis_in_stance).x();
  if (std::abs(h) > 1e-9 || std::abs(out.knee_correction) > 0.5 || foot_x <= 0.0) {
    out.failure = "fitted heel strike cannot be put on the ground";
    return out;
  }
  if (biped::SwingFootVerticalVelocity(model, pre.q, pre.qd, pre.prosthesis_in_stance) >= 0.0) {
    out.failure = "swing foot not descending at heel strike";
    return out;
  }
  // The walk-on is judged under the scenario's contact physics, as the stumble step is.
  const bool strict = settings.stumble_run.strict_contact;
  const biped::ImpactResult impact = biped::ApplyImpact(model, pre);
  if (!impact.admissible() && strict) {
    out.failure = "inadmissible impact";
    return out;
  }
  gait::PhaseController controller(gait, settings.nominal);
  biped::SimulatorConfig sim;
  sim.max_steps = settings.steps_after;
  sim.max_time = (settings.steps_after + 2) * 3.0 * gait.step_time;
  sim.rel_tol = settings.rel_tol;
  sim.abs_tol = settings.abs_tol;
  sim.fall.nominal_step_time = gait.step_time;
  sim.fall.check_stance_contact = strict;
  sim.fall.check_impact_admissibility = strict;
  const biped::SimulationResult walk = biped::Simulate(model, impact.post, &controller, sim);
  if (walk.fell()) {
    std::ostringstream why;
    why << "fell in step " << walk.steps.back().index + 1 << ": "
        << biped::ToString(walk.fall_reason);
    out.failure = why.str();
    return out;
  }
  if (walk.status != biped::SimulationResult::Status::kCompletedSteps) {
    out.failure = "time limit";
    return out;
  }
  const biped::BipedState fixed = gait.FixedPoint();
  const double distance = std::max((walk.final_state.q - fixed.q).cwiseAbs().maxCoeff(),
                                   0.1 * (walk.final_state.qd - fixed.qd).cwiseAbs().maxCoeff());
  if (distance > settings.convergence_tolerance) {
    std::ostringstream why;
    why << "not back on the gait (distance " << distance << ")";
    out.failure = why.str();
    return out;
  }
  const auto in_unit = [](double k) { return k >= 0.0 && k <= 1.0; };
  if (settings.check_stumble_step && in_unit(k_h) && in_unit(k_p)) {
    for (int i = 0; i < settings.subintervals; ++i) {
      const double lo = static_cast<double>(i) / settings.subintervals;
      const double hi = static_cast<double>(i + 1) / settings.subintervals;
      if (k_h < lo - 1e-12 || k_h > hi + 1e-12) continue;
      const stumble::StumbleOutcome step = stumble::SimulateStumble(
          model, gait, settings.toe_catch,
          tracking::TrackedKneeStumble(fit, gait, k_h, 0.5 * (lo + hi), k_p, settings.knee),
          settings.stumble_run);
      if (!step.recovered) {
        out.failure = "stumble step with this knee: " + step.failure;
        return out;
      }
    }
  }
  out.success = true;
  return out;
}

Result<TargetSet> BuildTargetSet(const biped::BipedModel& model, const gait::Gait& gait,
                                 const stumble::StepLengthFit& fit,
                                 const TargetSetSettings& settings,
                                 const std::function<void(int, int)>& progress) {
  settings.Validate();
  TargetSet out;
  out.gait_index = fit.gait_index;
  out.step_length = fit.step_length;
  std::vector<Point2> successes, failures;
  const int n = settings.grid;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double e = settings.k_extension;
      // Snapped to 1e-12 so that grid points meant to be 0 or 1 are exactly inside [0, 1].
      const auto at = [&](int m) {
        const double k = -e + (1.0 + 2.0 * e) * m / (n - 1);
        return std::round(k * 1e12) / 1e12;
      };
      const double k_h = at(i);
      const double k_p = at(j);
      LabelledSample sample = LabelSample(model, gait, fit, k_h, k_p, settings);
      (sample.success ? successes : failures).push_back(sample.point);
      out.samples.push_back(std::move(sample));
    }
    if (progress) progress(i + 1, n);
  }
  out.successes = static_cast<int>(successes.size());
  Result<ConvexPolygon> hull = ConvexHull(successes);
  if (!hull) {
    return Fail("step length " + std::to_string(fit.step_length) +
                " m: " + std::to_string(successes.size()) + " successes of " +
                std::to_string(n * n) + " do not span a hull (" + hull.error().message + ")");
  }
  out.hull = *hull;
  Result<ConvexPolygon> target =
      Shrink(out.hull, failures, successes, settings.shrink_margin, &out.shrink);
  if (!target)
    return Fail("step length " + std::to_string(fit.step_length) + " m: " + target.error().message);
  out.target = *target;
  return out;
}

}  // namespace triprtd::targetset
