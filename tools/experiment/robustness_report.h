#pragma once
/// The "Robustness" section of report.json / report.md (in process and over DDS): perturbed
/// onsets, held-out humans, the adversarial audit and where those trials landed
/// (libs/experiment/robustness.h).

#include <string>

#include <nlohmann/json.hpp>

#include "triprtd/experiment/robustness.h"

namespace triprtd::experiment {

nlohmann::json RobustnessJson(const RobustnessResult& result, const RobustnessSettings& settings);
std::string RobustnessMarkdown(const RobustnessResult& result, const RobustnessSettings& settings);

}  // namespace triprtd::experiment
