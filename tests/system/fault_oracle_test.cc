// The fault harness's judge on synthetic rounds: each rule it checks must be caught when
// broken, and the legitimate outcomes of each fault must pass.
#include "fault_oracle.h"

#include <gtest/gtest.h>

namespace triprtd::faults {
namespace {

constexpr double kDeadline = 0.2;

OracleSettings Settings() {
  OracleSettings s;
  s.deadline_s = kDeadline;
  return s;
}

RoundRecord RoundWith(std::vector<Forwarded> forwarded, std::optional<Command> command) {
  RoundRecord r;
  r.request_id = 7;
  r.forwarded = std::move(forwarded);
  r.command = std::move(command);
  return r;
}

Command Recovery(int k, double kp, double t) { return {true, k, kp, t, ""}; }
Command Fallback(double t, std::string reason) { return {false, -1, 0.0, t, std::move(reason)}; }

TEST(FaultSchedule, ParsesPhasesAndAssignsRounds) {
  auto s = ParseSchedule("none:2,drop:1,kill9:3");
  ASSERT_TRUE(s.has_value()) << s.error().message;
  ASSERT_EQ(s->size(), 3u);
  EXPECT_EQ(FaultOfRound(*s, 0), Fault::kNone);
  EXPECT_EQ(FaultOfRound(*s, 1), Fault::kNone);
  EXPECT_EQ(FaultOfRound(*s, 2), Fault::kDrop);
  EXPECT_EQ(FaultOfRound(*s, 3), Fault::kKill9);
  EXPECT_EQ(FaultOfRound(*s, 5), Fault::kKill9);
  EXPECT_EQ(FaultOfRound(*s, 6), Fault::kNone);  // after the schedule
  EXPECT_EQ(DeadWorkersFor(Fault::kKill3), 3);
  EXPECT_EQ(DeadWorkersFor(Fault::kDrop), 0);
}

TEST(FaultSchedule, RefusesBadEntriesNamingThem) {
  for (const char* bad : {"", "drop", "drop:0", "drop:x", "flood:3", "drop:2,"}) {
    auto s = ParseSchedule(bad);
    if (std::string_view(bad) == "drop:2,") {
      EXPECT_TRUE(s.has_value()) << "a trailing comma ends the list";
      continue;
    }
    ASSERT_FALSE(s.has_value()) << bad;
    if (*bad != '\0') {
      EXPECT_NE(s.error().message.find(bad), std::string::npos) << s.error().message;
    }
  }
}

TEST(FaultOracle, LowestFeasibleInTimeIsARecovery) {
  const auto r = RoundWith({{2, false, 0, 0.002}, {4, true, 0.41, 0.003}, {6, true, 0.65, 0.003}},
                           Recovery(4, 0.41, 0.01));
  EXPECT_EQ(Judge(r, Settings()).verdict, Verdict::kRecovery);
}

TEST(FaultOracle, AStaleResultAppliedIsAViolation) {
  // K̄p 4 of this round answered 0.41; the command applies 0.43, an older round's answer.
  const auto r = RoundWith({{4, true, 0.41, 0.003}}, Recovery(4, 0.43, 0.01));
  const Judgement j = Judge(r, Settings());
  EXPECT_EQ(j.verdict, Verdict::kViolation);
  EXPECT_NE(j.why.find("stale"), std::string::npos) << j.why;
}

TEST(FaultOracle, AResultNeverForwardedOrInfeasibleIsAViolation) {
  EXPECT_EQ(Judge(RoundWith({}, Recovery(3, 0.3, 0.01)), Settings()).verdict, Verdict::kViolation);
  EXPECT_EQ(Judge(RoundWith({{3, false, 0.3, 0.002}}, Recovery(3, 0.3, 0.01)), Settings()).verdict,
            Verdict::kViolation);
  // Forwarded only after the command was seen: the arbiter cannot have used it.
  EXPECT_EQ(Judge(RoundWith({{3, true, 0.3, 0.02}}, Recovery(3, 0.3, 0.01)), Settings()).verdict,
            Verdict::kViolation);
}

TEST(FaultOracle, SkippingALowerFeasibleResultInTimeIsAViolation) {
  // What counting duplicates as distinct workers, or deciding on reordered results before the
  // lower K̄p are in, would do.
  const auto r =
      RoundWith({{6, true, 0.65, 0.002}, {1, true, 0.15, 0.015}}, Recovery(6, 0.65, 0.003));
  const Judgement j = Judge(r, Settings());
  EXPECT_EQ(j.verdict, Verdict::kViolation);
  EXPECT_NE(j.why.find("K̄p 1"), std::string::npos) << j.why;
}

TEST(FaultOracle, AResultPastTheDeadlineMayNotBeAppliedNorBeRequired) {
  // The delayed lowest K̄p (past the deadline) is not required …
  const auto ok = RoundWith({{5, true, 0.55, 0.003}, {1, true, 0.15, kDeadline + 0.2}},
                            Recovery(5, 0.55, kDeadline));
  EXPECT_EQ(Judge(ok, Settings()).verdict, Verdict::kRecovery);
  // … and applying it would be applying a late result.
  const auto late =
      RoundWith({{1, true, 0.15, kDeadline + 0.2}}, Recovery(1, 0.15, kDeadline + 0.21));
  EXPECT_EQ(Judge(late, Settings()).verdict, Verdict::kViolation);
}

TEST(FaultOracle, FallbackOnlyWithoutAFeasibleResultInTime) {
  EXPECT_EQ(Judge(RoundWith({{2, false, 0, 0.002}}, Fallback(kDeadline, "deadline: 1/10 results")),
                  Settings())
                .verdict,
            Verdict::kFallback);
  EXPECT_EQ(Judge(RoundWith({}, Fallback(kDeadline, "no results")), Settings()).verdict,
            Verdict::kFallback);
  const auto bad = RoundWith({{2, true, 0.25, 0.002}}, Fallback(kDeadline, "no results"));
  EXPECT_EQ(Judge(bad, Settings()).verdict, Verdict::kViolation);
}

TEST(FaultOracle, LateDecisionTwoCommandsAndNoCommand) {
  const Judgement late = Judge(RoundWith({}, Fallback(kDeadline + 0.2, "no results")), Settings());
  EXPECT_EQ(late.verdict, Verdict::kViolation);
  EXPECT_NE(late.why.find("deadline"), std::string::npos) << late.why;
  auto twice = RoundWith({{4, true, 0.41, 0.003}}, Recovery(4, 0.41, 0.01));
  twice.extra_commands = 1;
  EXPECT_EQ(Judge(twice, Settings()).verdict, Verdict::kViolation);
  EXPECT_EQ(Judge(RoundWith({}, std::nullopt), Settings()).verdict, Verdict::kLost);
}

TEST(FaultOracle, NoCommandIsExcusedOnlyWhenTheArbiterWasKilledUndecided) {
  auto killed = RoundWith({{4, true, 0.41, 0.003}}, std::nullopt);
  killed.arbiter_killed_undecided = true;
  EXPECT_EQ(Judge(killed, Settings()).verdict, Verdict::kKilledUndecided);
  // A command that did come is judged as any: the kill excuses only a missing one.
  auto decided = RoundWith({{4, true, 0.41, 0.003}}, Fallback(kDeadline, "no results"));
  decided.arbiter_killed_undecided = true;
  EXPECT_EQ(Judge(decided, Settings()).verdict, Verdict::kViolation);
}

}  // namespace
}  // namespace triprtd::faults
