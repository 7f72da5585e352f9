#pragma once
/// The experiment's report, written at the edge from libs/experiment's typed result: report.json
/// (the figures, per K̄h and per trial, beside the paper's) and report.md (the same as tables).
/// The DDS driver adds its deployment section to the same JSON object; nothing parses it back.

#include <string>

#include <nlohmann/json.hpp>

#include "triprtd/experiment/experiment.h"

namespace triprtd::experiment {

nlohmann::json ReportJson(const ExperimentResult& result, const ExperimentSettings& settings);
/// A trial's landing (landing.h) as the reports write it; null when it had none.
nlohmann::json LandingJson(const std::optional<Landing>& landing);
std::string ReportMarkdown(const ExperimentResult& result, const ExperimentSettings& settings);

}  // namespace triprtd::experiment
