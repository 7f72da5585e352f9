#pragma once
/// What opens a planning round, shared by the services that join it (DESIGN.md §5: the arbiter
/// and every planner worker read StumbleEvent and HumanPrediction themselves): the checks of the
/// two inputs, the plan a round asks for (solver, cost, deadline: the same flags on both, so one
/// launcher file states them once), and the PlanRequest those make — the worker plans from it,
/// and it is still what a re-plan off the critical path sends.

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "triprtd/idl/planning.h"
#include "triprtd/idl/state.h"
#include "triprtd/planner/step_safety.h"

namespace triprtd::services {

/// What every round of a deployment asks of its workers.
struct RoundSettings {
  CostKind cost = COST_ZERO;
  double preferred_kp = 0.5;  ///< [normalised], used with COST_PREFERRED
  double deadline_s = 0.075;  ///< the round's deadline from the StumbleEvent; the Ipopt budget [s]
  SolverKind solver = SOLVER_EXACT;
  /// The constraints over the whole step the workers certify; the obstacle's only where the
  /// bundle has one (RoundOptions::Resolve with the bundle's StepSafety::DefaultRequest).
  planner::SafetyRequest safety;
};

/// The flags behind RoundSettings, parsed into text and converted by Resolve.
struct RoundOptions {
  double deadline_ms = 75.0;
  std::string solver = "exact";
  std::string cost = "zero";
  double preferred_kp = 0.5;
  /// "auto" (every constraint the bundle has data for), "none", or a comma list of knee,
  /// ground, obstacle.
  std::string safety = "auto";
  /// `bundle_default`: what "auto" means (planner::StepSafety::DefaultRequest).
  RoundSettings Resolve(const planner::SafetyRequest& bundle_default = {}) const;
};
/// --deadline-ms and --solver always; --cost, --preferred-kp and --safety with `with_cost` (the
/// workers; the arbiter compares the costs the results carry and needs no cost of its own).
void AddRoundOptions(CLI::App& app, RoundOptions* options, bool with_cost);

/// Empty if the event can start a round, else "field: why" (request_id 0, a non-finite
/// q0_rad/qd0_rad_s/onset_time_s, a negative step_length_index). The ground-truth fields
/// are the predictor's business and are not checked here.
std::string Malformation(const StumbleEvent& event);
/// Empty if the prediction is usable, else "field: why" (request_id 0, kh_lo/kh_hi not
/// finite or outside [0, 1], kh_lo > kh_hi).
std::string Malformation(const HumanPrediction& prediction);

/// q0 and step index from the event, K̄h from the prediction, the rest from `settings`; the
/// request id and trial id are the event's.
PlanRequest MakePlanRequest(const StumbleEvent& event, const HumanPrediction& prediction,
                            const RoundSettings& settings);

const char* SolverName(SolverKind solver);

/// CLI11 check of a --safety value (planner::ParseSafetyRequest's error, or empty).
inline std::function<std::string(const std::string&)> SafetyRequestCheck() {
  return [](const std::string& v) -> std::string {
    const Result<planner::SafetyRequest> r = planner::ParseSafetyRequest(v, {});
    return r ? std::string() : r.error().message;
  };
}

}  // namespace triprtd::services
