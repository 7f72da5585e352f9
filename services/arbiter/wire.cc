#include "wire.h"

#include "wire_status.h"

#include <cmath>
#include <limits>

#include "service_support.h"

namespace triprtd::services::arbiter {
online::PlanResultData FromWire(const PlanResult& w) {
  online::PlanResultData r;
  r.request_id = w.request_id();
  r.worker_id = w.worker_id() <= static_cast<std::uint32_t>(std::numeric_limits<int>::max())
                    ? static_cast<int>(w.worker_id())
                    : -1;
  r.kp_lo = w.kp_lo();
  r.kp_hi = w.kp_hi();
  r.status = PlanStatusFromWire(w.status());
  r.kp_star = w.kp_star();
  r.cost = w.cost();
  r.margin = w.margin_m();
  r.feasible_set.reserve(w.feasible().size());
  for (const Interval& i : w.feasible()) r.feasible_set.emplace_back(i.lo(), i.hi());
  r.reach_us = w.reach_us();
  r.constraint_us = w.constraint_us();
  r.solve_us = w.solve_us();
  r.total_us = w.total_us();
  r.detail = w.detail().to_string();
  return r;
}

KneeCommand FallbackCommand(std::uint64_t request_id, std::uint32_t trial_id,
                            std::int32_t step_length_index, double kh_model,
                            std::string_view reason) {
  KneeCommand c;
  c.request_id(request_id);
  c.trial_id(trial_id);
  c.mode(KNEE_FALLBACK);
  c.kp_star(0.0);
  c.step_length_index(step_length_index);
  c.kh_model(std::isfinite(kh_model) ? kh_model : 0.0);
  c.valid_from_tick(0);
  c.valid_until_tick(std::numeric_limits<std::uint64_t>::max());
  c.kp_subinterval(-1);
  c.margin_m(0.0);
  c.reason(TruncateUtf8(reason, kMaxReasonBytes));
  return c;
}

KneeCommand CommandFor(const online::Decision& d, const StumbleEvent& e, const HumanPrediction& p,
                       std::string_view fallback_reason) {
  const double kh_model = 0.5 * (p.kh_lo() + p.kh_hi());
  if (!d.recovery()) {
    return FallbackCommand(e.request_id(), e.trial_id(), e.step_length_index(), kh_model,
                           fallback_reason.empty() ? std::string_view(d.reason) : fallback_reason);
  }
  KneeCommand c;
  c.request_id(e.request_id());
  c.trial_id(e.trial_id());
  c.mode(KNEE_RECOVERY);
  c.kp_star(d.kp_star);
  c.step_length_index(e.step_length_index());
  c.kh_model(kh_model);
  c.valid_from_tick(0);
  c.valid_until_tick(std::numeric_limits<std::uint64_t>::max());
  c.kp_subinterval(d.kp_index);
  c.margin_m(d.margin);
  c.reason("");
  return c;
}

}  // namespace triprtd::services::arbiter
