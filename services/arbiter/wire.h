#pragma once
/// The arbiter's codec: PlanResult -> online::PlanResultData (ArbiterCore screens the values),
/// and the KneeCommand of a Decision or of an explicit fallback.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "round_inputs.h"
#include "triprtd/idl/control.h"
#include "triprtd/idl/planning.h"
#include "triprtd/idl/state.h"
#include "triprtd/online/arbiter_core.h"

namespace triprtd::services::arbiter {

/// IDL bound of KneeCommand.reason (string<128>) [bytes].
inline constexpr std::size_t kMaxReasonBytes = 128;

// The checks of the round's inputs and the PlanRequest are services/common/round_inputs.h.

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
