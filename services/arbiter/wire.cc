#include "wire.h"

#include "wire_status.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "service_support.h"

namespace triprtd::services::arbiter {
namespace {

std::string Number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string Malformation(const StumbleEvent& e) {
  if (e.request_id() == 0) return "request_id: 0 names no planning round";
  for (std::size_t j = 0; j < e.q0_rad().size(); ++j) {
    if (!std::isfinite(e.q0_rad()[j]))
      return "q0_rad[" + std::to_string(j) + "]: not finite (" + Number(e.q0_rad()[j]) + ")";
  }
  for (std::size_t j = 0; j < e.qd0_rad_s().size(); ++j) {
    if (!std::isfinite(e.qd0_rad_s()[j])) {
      return "qd0_rad_s[" + std::to_string(j) + "]: not finite (" + Number(e.qd0_rad_s()[j]) + ")";
    }
  }
  if (e.step_length_index() < 0)
    return "step_length_index: " + std::to_string(e.step_length_index()) + " < 0";
  if (!std::isfinite(e.onset_time_s()))
    return "onset_time_s: not finite (" + Number(e.onset_time_s()) + ")";
  return {};
}

std::string Malformation(const HumanPrediction& p) {
  if (p.request_id() == 0) return "request_id: 0 names no planning round";
  for (const auto& [value, name] : {std::pair{p.kh_lo(), "kh_lo"}, std::pair{p.kh_hi(), "kh_hi"}}) {
    if (!std::isfinite(value)) return std::string(name) + ": not finite (" + Number(value) + ")";
    if (value < 0.0 || value > 1.0)
      return std::string(name) + ": " + Number(value) + " is outside [0, 1]";
  }
  if (p.kh_lo() > p.kh_hi())
    return "kh_lo > kh_hi: [" + Number(p.kh_lo()) + ", " + Number(p.kh_hi()) + "]";
  return {};
}

PlanRequest MakePlanRequest(const StumbleEvent& e, const HumanPrediction& p,
                            const RequestSettings& s) {
  PlanRequest r;
  r.request_id(e.request_id());
  r.trial_id(e.trial_id());
  r.q0_rad(e.q0_rad());
  r.step_length_index(e.step_length_index());
  r.kh_lo(p.kh_lo());
  r.kh_hi(p.kh_hi());
  r.cost(s.cost);
  r.preferred_kp(s.preferred_kp);
  r.deadline_s(s.deadline_s);
  r.solver(s.solver);
  return r;
}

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
