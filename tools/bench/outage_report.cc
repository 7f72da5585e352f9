#include "outage_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace triprtd::bench {
namespace {

using nlohmann::json;

constexpr double kLostWaitS = 2.0;         // the bench waits this long for a command
constexpr double kDeadlineSlackMs = 10.0;  // the allowance past the deadline
constexpr double kRespawnTargetS = 2.0;    // death of a service → its replacement ready

struct Decision {
  std::string mode;
  double kp_star = 0;
  int kp_index = -1;
};

bool SameDecision(const json& round, const Decision& in_process) {
  const std::string mode = round.value("mode", "");
  if (mode != in_process.mode) return false;
  if (mode != "recovery") return true;
  return round.value("kp_index", -2) == in_process.kp_index &&
         round.value("kp_star", -1.0) == in_process.kp_star;
}

std::string Fixed(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

std::string OrDash(const std::optional<double>& v, int digits) {
  return v ? Fixed(*v, digits) : "—";
}

// The restart record of `instance` into the row's common fields.
template <typename Row>
Result<void> TakeRestart(const json& status, const std::string& instance, Row* row) {
  if (!status.contains("processes") || !status.at("processes").is_array())
    return Fail("status file: no processes list");
  const json* process = nullptr;
  for (const json& p : status.at("processes")) {
    if (p.value("instance", "") == instance) process = &p;
  }
  if (process == nullptr) return Fail("status file: no process " + instance);
  row->kind = process->value("service", "");
  row->instance = instance;
  row->failed = process->value("failed", false);
  const json& restarts = process->at("restarts");
  row->restarts = static_cast<int>(restarts.size());
  if (restarts.empty()) return Fail("status file: " + instance + " was never restarted");
  const json& first = restarts.front();
  row->cause = first.value("cause", "");
  if (!first.at("ready_unix_s").is_null()) {
    row->time_to_ready = first.at("time_to_ready_s").get<double>();
    row->outage = first.at("outage_s").get<double>();
  }
  return {};
}

// The first restart of `instance` (TakeRestart has checked that there is one).
const json& FirstRestart(const json& status, const std::string& instance) {
  for (const json& p : status.at("processes")) {
    if (p.value("instance", "") == instance) return p.at("restarts").front();
  }
  throw std::logic_error("FirstRestart: no " + instance);
}

Result<std::vector<RealTimePass>> Passes(const json& realtime, const std::string& what) {
  if (!realtime.is_array() || realtime.empty())
    return Fail(what + ": expected realtime.json's rows");
  std::vector<RealTimePass> out;
  for (const json& r : realtime) {
    out.push_back({r.at("trials").get<int>(), r.at("recovered").get<int>(),
                   r.at("recovery_plans").get<int>(), r.at("without_command").get<int>(),
                   r.at("causes").at("transport").get<int>()});
  }
  return out;
}

std::string PassText(const std::vector<RealTimePass>& passes) {
  std::string out;
  for (const RealTimePass& p : passes) {
    if (!out.empty()) out += "; ";
    out += std::to_string(p.recovery_plans) + " / " + std::to_string(p.recovered) + " / " +
           std::to_string(p.without_command) + " / " + std::to_string(p.transport);
  }
  return out;
}

}  // namespace

namespace {

Result<OutageRow> AnalyseOutageUnchecked(const json& status, const json& rounds,
                                         const std::string& instance, double deadline_ms) {
  OutageRow row;
  if (Result<void> ok = TakeRestart(status, instance, &row); !ok)
    return std::unexpected(ok.error());
  const json& first = FirstRestart(status, instance);
  const double died = first.at("exited_unix_s").get<double>();
  std::optional<double> ready;
  if (!first.at("ready_unix_s").is_null()) ready = first.at("ready_unix_s").get<double>();

  std::map<std::pair<int, int>, Decision> reference;
  for (const json& d : rounds.value("in_process", json::array())) {
    reference[{d.at("step").get<int>(), d.at("kh_index").get<int>()}] = {
        d.at("mode").get<std::string>(), d.at("kp_star").get<double>(),
        d.at("kp_index").get<int>()};
  }
  for (const json& series : rounds.value("series", json::array())) {
    for (const json& r : series.value("rounds", json::array())) {
      ++row.rounds;
      const double sent = r.at("sent_unix_s").get<double>();
      const bool lost = r.at("e2e_us").is_null();
      const double wait_s = lost ? kLostWaitS : r.at("e2e_us").get<double>() * 1e-6;
      const auto it = reference.find({r.at("step").get<int>(), r.at("kh_index").get<int>()});
      if (it == reference.end()) {
        return Fail("rounds file: no in-process decision for step " +
                    std::to_string(r.at("step").get<int>()) + ", K_h " +
                    std::to_string(r.at("kh_index").get<int>()));
      }
      const bool equal = SameDecision(r, it->second);
      row.without_command += lost;
      if (!lost) {
        row.max_wait_ms = std::max(row.max_wait_ms, 1e3 * wait_s);
        row.over_deadline += 1e3 * wait_s > deadline_ms + kDeadlineSlackMs;
      }
      // In the outage: in flight at some moment between the death and the replacement's ready.
      const bool in_outage = sent + wait_s >= died && (!ready || sent <= *ready);
      if (in_outage) {
        ++row.rounds_in_outage;
        row.without_command_in_outage += lost;
        row.fallbacks_in_outage += r.value("mode", "") == "fallback";
        row.degraded_in_outage += !equal;
        if (!lost) row.max_wait_in_outage_ms = std::max(row.max_wait_in_outage_ms, 1e3 * wait_s);
      } else if (sent + wait_s < died) {
        row.unequal_before_kill += !equal;
      }
      if (ready && sent >= *ready) {
        if (equal && !row.first_equal_after_ready) row.first_equal_after_ready = sent - *ready;
        row.unequal_after_ready += !equal;
      }
    }
  }
  return row;
}

// The respawn target, common to both parts of the study.
void ReadinessMisses(const std::string& instance, const std::optional<double>& time_to_ready,
                     std::vector<std::string>* misses) {
  if (!time_to_ready) {
    misses->push_back(instance + ": its replacement never said READY=1");
  } else if (*time_to_ready > kRespawnTargetS) {
    misses->push_back(instance + ": respawn to ready " + Fixed(*time_to_ready, 3) + " s > " +
                      Fixed(kRespawnTargetS, 0) + " s");
  }
}

}  // namespace

std::vector<std::string> OutageMisses(const OutageRow& row, double deadline_ms) {
  std::vector<std::string> misses;
  ReadinessMisses(row.instance, row.time_to_ready, &misses);
  if (row.kind != "arbiter" && row.without_command > 0) {
    misses.push_back(row.instance + ": " + std::to_string(row.without_command) +
                     " rounds without a KneeCommand while only it was down");
  }
  if (row.kind != "arbiter" && row.over_deadline > 0) {
    misses.push_back(row.instance + ": " + std::to_string(row.over_deadline) +
                     " rounds waited longer than " + Fixed(deadline_ms + kDeadlineSlackMs, 0) +
                     " ms");
  }
  if (row.unequal_before_kill > 0) {
    misses.push_back(row.instance + ": " + std::to_string(row.unequal_before_kill) +
                     " rounds before the kill decided otherwise than in process");
  }
  if (!row.first_equal_after_ready) {
    misses.push_back(row.instance + ": no decision after the restart equals the in-process one");
  }
  if (row.failed) misses.push_back(row.instance + ": failed (past its restart limit)");
  return misses;
}

namespace {

Result<ExperimentOutageRow> AnalyseExperimentUnchecked(const json& status, const json& realtime,
                                                       const json& baseline,
                                                       const std::string& instance) {
  ExperimentOutageRow row;
  if (Result<void> ok = TakeRestart(status, instance, &row); !ok)
    return std::unexpected(ok.error());
  Result<std::vector<RealTimePass>> passes = Passes(realtime, instance + "'s realtime.json");
  if (!passes) return std::unexpected(passes.error());
  Result<std::vector<RealTimePass>> base = Passes(baseline, "the baseline's realtime.json");
  if (!base) return std::unexpected(base.error());
  if (passes->size() != base->size())
    return Fail(instance + ": " + std::to_string(passes->size()) + " passes, the baseline " +
                std::to_string(base->size()));
  row.passes = std::move(*passes);
  row.baseline = std::move(*base);
  return row;
}

}  // namespace

// A field of the wrong type or missing throws in nlohmann::json: the input file is malformed,
// an expected failure, so it comes back as a value naming what was wrong.
Result<OutageRow> AnalyseOutage(const json& status, const json& rounds, const std::string& instance,
                                double deadline_ms) {
  try {
    return AnalyseOutageUnchecked(status, rounds, instance, deadline_ms);
  } catch (const json::exception& e) {
    return Fail(instance + ": malformed status or rounds file: " + e.what());
  }
}

Result<ExperimentOutageRow> AnalyseExperimentOutage(const json& status, const json& realtime,
                                                    const json& baseline,
                                                    const std::string& instance) {
  try {
    return AnalyseExperimentUnchecked(status, realtime, baseline, instance);
  } catch (const json::exception& e) {
    return Fail(instance + ": malformed status or realtime.json: " + e.what());
  }
}

std::vector<std::string> ExperimentOutageMisses(const ExperimentOutageRow& row) {
  std::vector<std::string> misses;
  ReadinessMisses(row.instance, row.time_to_ready, &misses);
  int without = 0;
  for (const RealTimePass& p : row.passes) without += p.without_command;
  if (row.kind != "arbiter" && without > 0) {
    misses.push_back(row.instance + ": " + std::to_string(without) +
                     " stumbles without a KneeCommand while only it was down");
  }
  if (!row.passes.empty() && row.passes.back().recovery_plans != row.baseline.back().recovery_plans)
    misses.push_back(row.instance + ": the pass after the respawn had " +
                     std::to_string(row.passes.back().recovery_plans) +
                     " recovery plans, the undisturbed run " +
                     std::to_string(row.baseline.back().recovery_plans));
  if (row.failed) misses.push_back(row.instance + ": failed (past its restart limit)");
  return misses;
}

std::string ExperimentOutageMarkdown(const std::vector<ExperimentOutageRow>& rows) {
  std::ostringstream md;
  md << "\n## During the real-time experiment\n\n"
     << "Each pass: one stumble per K̄h of every step length, simulated time following the wall "
        "clock from the catch (the simulator in real-time mode, the knee tracker in the loop); "
        "the instance is SIGKILLed during the first pass, the second pass is the system after "
        "its respawn. Per pass: recovery plans / recovered / without a KneeCommand / falls by "
        "transport (the plan late or never applied, or no KneeTorque in time); the undisturbed "
        "run beside it.\n\n"
     << "| killed | cause | respawn → ready [s] | outage [s] | per pass: plans / recovered / "
        "without command / transport | undisturbed | targets |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const ExperimentOutageRow& r : rows) {
    md << "| " << r.instance << " | " << r.cause << " | " << OrDash(r.time_to_ready, 3) << " | "
       << OrDash(r.outage, 3) << " | " << PassText(r.passes) << " | " << PassText(r.baseline)
       << " | " << (ExperimentOutageMisses(r).empty() ? "met" : "**missed**") << " |\n";
  }
  bool any = false;
  for (const ExperimentOutageRow& r : rows) {
    for (const std::string& m : ExperimentOutageMisses(r)) {
      if (!any) md << "\nMissed:\n\n";
      any = true;
      md << "- " << m << "\n";
    }
  }
  return md.str();
}

json OutageJson(const std::vector<OutageRow>& rows, double deadline_ms,
                const std::vector<ExperimentOutageRow>& experiment) {
  json list = json::array();
  for (const OutageRow& r : rows) {
    const auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
    list.push_back({{"kind", r.kind},
                    {"instance", r.instance},
                    {"cause", r.cause},
                    {"restarts", r.restarts},
                    {"failed", r.failed},
                    {"time_to_ready_s", opt(r.time_to_ready)},
                    {"outage_s", opt(r.outage)},
                    {"rounds", r.rounds},
                    {"rounds_in_outage", r.rounds_in_outage},
                    {"fallbacks_in_outage", r.fallbacks_in_outage},
                    {"degraded_in_outage", r.degraded_in_outage},
                    {"without_command", r.without_command},
                    {"without_command_in_outage", r.without_command_in_outage},
                    {"unequal_before_kill", r.unequal_before_kill},
                    {"max_wait_in_outage_ms", r.max_wait_in_outage_ms},
                    {"max_wait_ms", r.max_wait_ms},
                    {"over_deadline", r.over_deadline},
                    {"first_equal_after_ready_s", opt(r.first_equal_after_ready)},
                    {"unequal_after_ready", r.unequal_after_ready},
                    {"misses", OutageMisses(r, deadline_ms)}});
  }
  json during_experiment = json::array();
  for (const ExperimentOutageRow& r : experiment) {
    const auto passes = [](const std::vector<RealTimePass>& ps) {
      json out = json::array();
      for (const RealTimePass& p : ps) {
        out.push_back({{"trials", p.trials},
                       {"recovered", p.recovered},
                       {"recovery_plans", p.recovery_plans},
                       {"without_command", p.without_command},
                       {"transport", p.transport}});
      }
      return out;
    };
    during_experiment.push_back(
        {{"kind", r.kind},
         {"instance", r.instance},
         {"cause", r.cause},
         {"restarts", r.restarts},
         {"failed", r.failed},
         {"time_to_ready_s", r.time_to_ready ? json(*r.time_to_ready) : json(nullptr)},
         {"outage_s", r.outage ? json(*r.outage) : json(nullptr)},
         {"passes", passes(r.passes)},
         {"undisturbed", passes(r.baseline)},
         {"misses", ExperimentOutageMisses(r)}});
  }
  return {{"deadline_ms", deadline_ms},
          {"rows", std::move(list)},
          {"during_experiment", std::move(during_experiment)}};
}

std::string OutageMarkdown(const std::vector<OutageRow>& rows, double deadline_ms,
                           const std::string& setup) {
  std::ostringstream md;
  md << "# Outage study: one process SIGKILLed, respawned by the launcher\n\n"
     << setup << "\n\n"
     << "Outage = death → the replacement's READY=1 (sd_notify, when its readiness handshake "
        "says it serves); a round is *in* the outage when it was in flight at some moment of it. "
        "Degraded = decided otherwise than the in-process planner decides the same step and "
        "K̄h. Targets: respawn to ready ≤ 2 s; rounds without a KneeCommand only while the "
        "arbiter is down; no round waits past the deadline + 10 ms ("
     << Fixed(deadline_ms + kDeadlineSlackMs, 0)
     << " ms) while another kind is down; every decision before the kill and after the "
        "replacement is ready equal to the in-process one.\n\n"
     << "| killed | cause | respawn → ready [s] | outage [s] | rounds (in outage) | fallbacks "
        "in outage | degraded in outage | without command (in outage) | max wait in outage "
        "[ms] | max wait [ms] | > deadline + 10 ms | first equal after ready [s] | unequal "
        "after ready | targets |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const OutageRow& r : rows) {
    const std::vector<std::string> misses = OutageMisses(r, deadline_ms);
    md << "| " << r.instance << " | " << r.cause << " | " << OrDash(r.time_to_ready, 3) << " | "
       << OrDash(r.outage, 3) << " | " << r.rounds << " (" << r.rounds_in_outage << ") | "
       << r.fallbacks_in_outage << " | " << r.degraded_in_outage << " | " << r.without_command
       << " (" << r.without_command_in_outage << ") | " << Fixed(r.max_wait_in_outage_ms, 1)
       << " | " << Fixed(r.max_wait_ms, 1) << " | " << r.over_deadline << " | "
       << OrDash(r.first_equal_after_ready, 3) << " | " << r.unequal_after_ready << " | "
       << (misses.empty() ? "met" : "**missed**") << " |\n";
  }
  bool any = false;
  for (const OutageRow& r : rows) {
    for (const std::string& m : OutageMisses(r, deadline_ms)) {
      if (!any) md << "\nMissed:\n\n";
      any = true;
      md << "- " << m << "\n";
    }
  }
  return md.str();
}

}  // namespace triprtd::bench
