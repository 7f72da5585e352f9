#pragma once
/// What the DDS driver adds to the experiment's report (report.h): the deployment's section —
/// latencies over DDS, the comparison with the in-process planner, message counts — and the
/// real-time study's table.

#include <string>

#include <nlohmann/json.hpp>

#include "deployment_report.h"
#include "real_time_study.h"

namespace triprtd::experiment {

nlohmann::json DeploymentJson(const services::DeploymentSummary& summary);
std::string DeploymentMarkdown(const services::DeploymentSummary& summary);
/// One row per added latency (report.json's deployment.real_time).
nlohmann::json RealTimeJson(const services::RealTimeStudy& study);
/// "## Real-time mode" and its table; empty without rows.
std::string RealTimeMarkdown(const services::RealTimeStudy& study);

}  // namespace triprtd::experiment
