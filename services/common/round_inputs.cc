#include "round_inputs.h"

#include <cmath>
#include <sstream>
#include <utility>

namespace triprtd::services {
namespace {

std::string Number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

RoundSettings RoundOptions::Resolve(const planner::SafetyRequest& bundle_default) const {
  RoundSettings s;
  s.deadline_s = 1e-3 * deadline_ms;
  s.solver = solver == "ipopt" ? SOLVER_IPOPT : SOLVER_EXACT;
  s.cost = cost == "preferred" ? COST_PREFERRED : cost == "knee_work" ? COST_KNEE_WORK : COST_ZERO;
  s.preferred_kp = preferred_kp;
  // The option's check has refused anything ParseSafetyRequest would.
  s.safety = planner::ParseSafetyRequest(safety, bundle_default).value_or(bundle_default);
  return s;
}

void AddRoundOptions(CLI::App& app, RoundOptions* o, bool with_cost) {
  app.add_option("--deadline-ms", o->deadline_ms,
                 "The round's deadline from the StumbleEvent's arrival (wall time): results are "
                 "accepted until then, and it is Ipopt's budget [ms]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--solver", o->solver, "Solver the workers run (the same on every service)")
      ->capture_default_str()
      ->check(CLI::IsMember({"exact", "ipopt"}));
  if (!with_cost) return;
  app.add_option("--cost", o->cost, "Cost phi(k_p) the workers minimise")
      ->capture_default_str()
      ->check(CLI::IsMember({"zero", "preferred", "knee_work"}));
  app.add_option("--preferred-kp", o->preferred_kp,
                 "k_p the preferred cost pulls toward, in [0, 1]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--safety", o->safety, planner::kSafetyRequestHelp)
      ->capture_default_str()
      ->check(SafetyRequestCheck());
}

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
                            const RoundSettings& s) {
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
  r.knee_limits(s.safety.knee_limits);
  r.ground_clearance(s.safety.ground_clearance);
  r.obstacle_clearance(s.safety.obstacle_clearance);
  return r;
}

const char* SolverName(SolverKind solver) { return solver == SOLVER_IPOPT ? "ipopt" : "exact"; }

}  // namespace triprtd::services
