#pragma once
/// Pictures of the experiment report: the paper's Fig. 2b (X_T, the reachable sets of every K̄p
/// and the chosen one) and Fig. 3 (stick figures of one stumble, TRIP-RTD against the nominal
/// knee), for one feasible K̄h near the middle of the protocol.

#include <filesystem>

#include "triprtd/experiment/experiment.h"
#include "triprtd/experiment/robustness.h"

namespace triprtd::experiment {

/// Writes into `dir`/plots; a picture that cannot be drawn is a printed warning, not an error.
void MakeReportPlots(const biped::BipedModel& model, const std::vector<StepLengthInputs>& steps,
                     const ExperimentResult& result, const ExperimentSettings& settings,
                     const std::filesystem::path& dir, const std::filesystem::path& plot_dir);

/// plots/robustness_landings.png: for up to 4 feasible K̄h (those with the most robustness
/// landings), X_T, X_R(k_p*) at the nominal onset and the heel strikes of the nominal-onset,
/// perturbed-onset and held-out trials. A picture that cannot be drawn is a printed warning.
void MakeRobustnessPlot(const biped::BipedModel& model, const std::vector<StepLengthInputs>& steps,
                        const ExperimentResult& result, const RobustnessResult& robust,
                        const ExperimentSettings& settings, const std::filesystem::path& dir,
                        const std::filesystem::path& plot_dir);

}  // namespace triprtd::experiment
