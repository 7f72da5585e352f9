#include "fault_oracle.h"

#include <array>
#include <charconv>
#include <cstdio>
#include <utility>

namespace triprtd::faults {
namespace {

constexpr std::array<std::pair<Fault, std::string_view>, 11> kNames{{
    {Fault::kNone, "none"},
    {Fault::kDrop, "drop"},
    {Fault::kDuplicate, "duplicate"},
    {Fault::kReorder, "reorder"},
    {Fault::kStale, "stale"},
    {Fault::kDelay, "delay"},
    {Fault::kArbiterTerm, "arbiter_term"},
    {Fault::kArbiterKill, "arbiter_kill"},
    {Fault::kKill1, "kill1"},
    {Fault::kKill3, "kill3"},
    {Fault::kKill9, "kill9"},
}};

std::string Ms(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f ms", 1e3 * s);
  return b;
}

}  // namespace

std::string_view ToString(Fault fault) {
  for (const auto& [f, name] : kNames) {
    if (f == fault) return name;
  }
  return "?";
}

std::string_view ToString(Verdict verdict) {
  switch (verdict) {
    case Verdict::kRecovery: return "recovery";
    case Verdict::kFallback: return "fallback";
    case Verdict::kLost: return "lost";
    case Verdict::kKilledUndecided: return "killed_undecided";
    case Verdict::kViolation: return "violation";
  }
  return "?";
}

Result<std::vector<Phase>> ParseSchedule(std::string_view text) {
  std::vector<Phase> out;
  while (!text.empty()) {
    const std::size_t comma = text.find(',');
    const std::string_view entry = text.substr(0, comma);
    text = comma == std::string_view::npos ? std::string_view{} : text.substr(comma + 1);
    const std::size_t colon = entry.find(':');
    if (colon == std::string_view::npos)
      return Fail("schedule entry '" + std::string(entry) + "': expected FAULT:ROUNDS");
    const std::string_view name = entry.substr(0, colon), count = entry.substr(colon + 1);
    Phase p;
    bool known = false;
    for (const auto& [f, n] : kNames) {
      if (n == name) p.fault = f, known = true;
    }
    if (!known)
      return Fail("schedule entry '" + std::string(entry) + "': unknown fault '" +
                  std::string(name) + "'");
    const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), p.rounds);
    if (ec != std::errc{} || end != count.data() + count.size() || p.rounds < 1) {
      return Fail("schedule entry '" + std::string(entry) + "': rounds must be an integer >= 1");
    }
    out.push_back(p);
  }
  if (out.empty()) return Fail("schedule is empty");
  return out;
}

Fault FaultOfRound(const std::vector<Phase>& schedule, int round) {
  for (const Phase& p : schedule) {
    if (round < p.rounds) return p.fault;
    round -= p.rounds;
  }
  return Fault::kNone;
}

int DeadWorkersFor(Fault fault) {
  switch (fault) {
    case Fault::kKill1: return 1;
    case Fault::kKill3: return 3;
    case Fault::kKill9: return 9;
    default: return 0;
  }
}

Judgement Judge(const RoundRecord& round, const OracleSettings& s) {
  if (!round.command) {
    if (round.arbiter_killed_undecided)
      return {Verdict::kKilledUndecided, "its arbiter was killed before deciding"};
    return {Verdict::kLost, "no KneeCommand"};
  }
  const Command& c = *round.command;
  if (round.extra_commands > 0) {
    return {Verdict::kViolation,
            std::to_string(1 + round.extra_commands) + " KneeCommands for one round"};
  }
  if (c.t_s > s.deadline_s + s.decision_slack_s) {
    return {Verdict::kViolation,
            "decided " + Ms(c.t_s) + " after the request, deadline " + Ms(s.deadline_s)};
  }
  // The lowest feasible K̄p that surely reached the arbiter before the deadline.
  const Forwarded* best = nullptr;
  for (const Forwarded& f : round.forwarded) {
    if (f.feasible && f.t_s <= s.deadline_s - s.delivery_margin_s &&
        (best == nullptr || f.worker < best->worker)) {
      best = &f;
    }
  }
  if (!c.recovery) {
    if (best != nullptr) {
      return {Verdict::kViolation,
              "fell back (" + c.reason + ") although K̄p " + std::to_string(best->worker) +
                  " was feasible and forwarded " + Ms(best->t_s) + " after the request"};
    }
    return {Verdict::kFallback, c.reason};
  }
  const Forwarded* applied = nullptr;
  for (const Forwarded& f : round.forwarded) {
    if (f.worker == c.kp_subinterval && f.feasible && f.kp_star == c.kp_star && f.t_s <= c.t_s)
      applied = &f;
  }
  if (applied == nullptr) {
    return {
        Verdict::kViolation,
        "applied K̄p " + std::to_string(c.kp_subinterval) + " k_p* " + std::to_string(c.kp_star) +
            ", which is no result forwarded for this round before the command (stale or invented)"};
  }
  if (applied->t_s > s.deadline_s + s.delivery_margin_s) {
    return {Verdict::kViolation, "applied K̄p " + std::to_string(c.kp_subinterval) + " forwarded " +
                                     Ms(applied->t_s) + " after the request, past the deadline " +
                                     Ms(s.deadline_s)};
  }
  if (best != nullptr && best->worker < c.kp_subinterval) {
    return {Verdict::kViolation, "chose K̄p " + std::to_string(c.kp_subinterval) + " although K̄p " +
                                     std::to_string(best->worker) + " was feasible and in time"};
  }
  return {Verdict::kRecovery, {}};
}

}  // namespace triprtd::faults
