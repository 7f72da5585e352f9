#pragma once
/// The fault-injection harness's schedule and its judge (tests/system/fault_test.sh). Pure: the
/// bridge (fault_bridge.cc) records what it forwarded to the arbiter and when, and what the
/// arbiter commanded; Judge() says whether that command is one the arbiter was allowed to give.
///
/// The rule it checks (the arbiter's contract, services/arbiter/README.md, with the zero cost):
/// a recovery must apply a result the bridge really forwarded for that round (never one of an
/// older round, never one it never saw), before the deadline; the chosen K̄p must be the lowest
/// feasible one among those in time; a fallback is allowed only when no feasible result was in
/// time; and the decision comes by the deadline.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "triprtd/common/result.h"

namespace triprtd::faults {

enum class Fault {
  kNone,
  kDrop,         ///< each result dropped with probability 0.4
  kDuplicate,    ///< each result sent three times; the lower half of the K̄p held back 15 ms
  kReorder,      ///< the round's results released highest K̄p first, 1 ms apart
  kStale,        ///< the previous round's results injected before this round's
  kDelay,        ///< the lowest feasible K̄p's result held until after the deadline
  kArbiterTerm,  ///< SIGTERM to the arbiter mid-round (results held back), then a new arbiter
  kArbiterKill,  ///< SIGKILL to the arbiter mid-trial (after its command), then a new arbiter
  kKill1,        ///< SIGKILL to workers mid-plan until 1 of them is dead
  kKill3,        ///< … until 3 are dead
  kKill9,        ///< … until 9 are dead
};

std::string_view ToString(Fault fault);

struct Phase {
  Fault fault = Fault::kNone;
  int rounds = 0;
};

/// "none:2,drop:6,…,kill9:10" (names as ToString). Errors name the bad entry.
Result<std::vector<Phase>> ParseSchedule(std::string_view text);
/// The fault of the `round`-th planning round (0-based); kNone after the schedule.
Fault FaultOfRound(const std::vector<Phase>& schedule, int round);
/// Workers dead from this fault on (cumulative kills): 1, 3, 9; 0 for the others.
int DeadWorkersFor(Fault fault);

/// A PlanResult the bridge wrote to the arbiter for the round (genuine: from a worker, for
/// this request id). Times are seconds since the bridge saw the round's PlanRequest.
struct Forwarded {
  int worker = -1;
  bool feasible = false;
  double kp_star = 0.0;
  double t_s = 0.0;
};

struct Command {
  bool recovery = false;
  int kp_subinterval = -1;
  double kp_star = 0.0;
  double t_s = 0.0;  ///< when the bridge took it, since the PlanRequest
  std::string reason;
};

struct RoundRecord {
  std::uint64_t request_id = 0;
  Fault fault = Fault::kNone;
  std::vector<Forwarded> forwarded;  ///< genuine results written to the arbiter, first copies
  std::optional<Command> command;
  int extra_commands = 0;  ///< KneeCommands after the first for this round
  /// The bridge SIGKILLed the round's arbiter while it was undecided, before its deadline: a
  /// killed process cannot answer, so the missing command is the fault's, not the arbiter's.
  bool arbiter_killed_undecided = false;
};

struct OracleSettings {
  double deadline_s = 0.2;
  /// A result written this long before the deadline has reached the arbiter before it (a
  /// loopback delivery on a loaded 2-core machine is < 10 ms at p99; the margin is 4×).
  double delivery_margin_s = 0.04;
  /// The decision may be seen this long after the deadline: the arbiter's write, the delivery
  /// to the bridge and the bridge's 1 ms poll, on a loaded machine.
  double decision_slack_s = 0.05;
};

/// kLost: no command, for no reason the bridge caused (a defect); kKilledUndecided: no command
/// because the arbiter was SIGKILLed mid-round.
enum class Verdict { kRecovery, kFallback, kLost, kKilledUndecided, kViolation };
std::string_view ToString(Verdict verdict);

struct Judgement {
  Verdict verdict = Verdict::kLost;
  std::string why;  ///< for a violation: what rule, with the numbers
};

Judgement Judge(const RoundRecord& round, const OracleSettings& settings);

}  // namespace triprtd::faults
