#pragma once
/// The arbiter's codec: checks of the StumbleEvent and HumanPrediction that start a round,
/// the PlanRequest built from them, PlanResult -> online::PlanResultData (ArbiterCore screens
/// the values), and the KneeCommand of a Decision or of an explicit fallback.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "triprtd/idl/control.h"
#include "triprtd/idl/planning.h"
#include "triprtd/idl/state.h"
#include "triprtd/online/arbiter_core.h"

namespace triprtd::services::arbiter {

/// IDL bound of KneeCommand.reason (string<128>) [bytes].
inline constexpr std::size_t kMaxReasonBytes = 128;

/// What every PlanRequest of this arbiter asks for (from its flags).
struct RequestSettings {
  CostKind cost = COST_ZERO;
  double preferred_kp = 0.5;  ///< [normalised], used with COST_PREFERRED
  double deadline_s = 0.075;  ///< solver budget [s]
  SolverKind solver = SOLVER_EXACT;
};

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
                            const RequestSettings& settings);

/// A worker's result as ArbiterCore screens it. A worker id beyond int's range becomes −1 and
/// an unknown status keeps its raw value, so ArbiterCore rejects both as malformed.
online::PlanResultData FromWire(const PlanResult& result);

/// The tracker's command for a decision: KNEE_RECOVERY with k_p*, its K̄p index and margin,
/// kh_model = mid of the predicted K̄h and the event's step length; or KNEE_FALLBACK with
/// `fallback_reason` (the decision's reason when empty). Valid for every tick.
KneeCommand CommandFor(const online::Decision& decision, const StumbleEvent& event,
                       const HumanPrediction& prediction, std::string_view fallback_reason = {});

/// An explicit KNEE_FALLBACK that says why (cut to kMaxReasonBytes on a UTF-8 boundary).
KneeCommand FallbackCommand(std::uint64_t request_id, std::uint32_t trial_id,
                            std::int32_t step_length_index, double kh_model,
                            std::string_view reason);

}  // namespace triprtd::services::arbiter
