#pragma once
/// The human_prediction codec: the StumbleEvent's ground-truth fields -> online::TrialTruth,
/// online::HumanPredictionData -> IDL HumanPrediction. The predictors check the truth
/// (finite, in [0, 1], an ordered subinterval containing k_h) and name the bad field.

#include <cstddef>

#include "triprtd/idl/planning.h"
#include "triprtd/idl/state.h"
#include "triprtd/online/predictor.h"

namespace triprtd::services::human_prediction {

/// IDL bound of HumanPrediction.predictor (string<32>) [bytes].
inline constexpr std::size_t kMaxPredictorBytes = 32;

/// k_h = truth_kh, K̄h subinterval = [truth_kh_lo, truth_kh_hi].
online::TrialTruth TruthFromWire(const StumbleEvent& event);

HumanPrediction ToWire(const online::HumanPredictionData& prediction);

}  // namespace triprtd::services::human_prediction
