#pragma once
/// A stumble in which the prosthetic knee follows a planned trajectory q̃_p(τ; k_p) of the fits
/// instead of a library knee plan: the simulated human recovers toward k_h, the knee tracks
/// the planned trajectory re-parameterised by the phase θ (the paper's eq. 8), timed by
/// k_h_model (the prosthesis does not know the human's k_h: the experiment uses the middle of
/// K̄h).

#include "triprtd/stumble/stumble_fits.h"
#include "triprtd/stumble/toe_catch.h"

namespace triprtd::stumble {

/// `fit` must outlive the returned spec. Throws ContractViolation for k outside [0, 1].
StumbleSpec PlannedKneeStumble(const StepLengthFit& fit, double k_h, double k_h_model, double k_p);

}  // namespace triprtd::stumble
