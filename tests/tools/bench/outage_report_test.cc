// The outage study's judge (tools/bench/outage_report.h) on hand-made status and rounds files:
// which rounds fall in the outage, what counts as degraded, the first decision equal to the
// in-process one after the replacement is ready, and the targets each kind must meet.
#include "outage_report.h"

#include <gtest/gtest.h>

namespace triprtd::bench {
namespace {

using nlohmann::json;

// A launcher status with `instance` of `service` SIGKILLed at t = 100 s and ready again at
// `ready` (null: never).
json Status(const std::string& service, const std::string& instance, json ready,
            double started = 100.1) {
  json restart{{"cause", "signal SIGKILL"},  {"exited_unix_s", 100.0},
               {"started_unix_s", started},  {"ready_unix_s", ready},
               {"time_to_ready_s", nullptr}, {"outage_s", nullptr}};
  if (!ready.is_null()) {
    restart["time_to_ready_s"] = ready.get<double>() - started;
    restart["outage_s"] = ready.get<double>() - 100.0;
  }
  return {
      {"processes",
       json::array({{{"instance", "other_0"}, {"service", "other"}, {"restarts", json::array()}},
                    {{"instance", instance},
                     {"service", service},
                     {"failed", false},
                     {"restarts", json::array({restart})}}})}};
}

json Round(double sent, json e2e_us, const std::string& mode, int kh, double kp = 0,
           int kp_index = -1) {
  return {{"sent_unix_s", sent}, {"e2e_us", e2e_us}, {"mode", mode},        {"step", 0},
          {"kh_index", kh},      {"kp_star", kp},    {"kp_index", kp_index}};
}

// In process: K̄h 0 falls back, K̄h 1 recovers with k_p 0.25 from K̄p 2.
json Rounds(json rounds) {
  return {
      {"series", json::array({{{"what", "spaced"}, {"rounds", std::move(rounds)}}})},
      {"in_process",
       json::array(
           {{{"step", 0}, {"kh_index", 0}, {"mode", "fallback"}, {"kp_star", 0}, {"kp_index", -1}},
            {{"step", 0},
             {"kh_index", 1},
             {"mode", "recovery"},
             {"kp_star", 0.25},
             {"kp_index", 2}}})}};
}

TEST(OutageReportTest, RoundsInFlightDuringTheOutageAreCountedAndJudgedAgainstInProcess) {
  const json rounds = Rounds(json::array({
      Round(99.0, 2000, "recovery", 1, 0.25, 2),    // before: equal
      Round(99.98, 76000, "fallback", 1),           // sent before the death, answered after: in
      Round(100.2, 75500, "fallback", 0),           // in, but equal to in process
      Round(100.45, 1500, "recovery", 1, 0.25, 2),  // after ready (100.4): the first equal
      Round(100.6, 1500, "recovery", 1, 0.25, 2),
  }));
  const Result<OutageRow> row = AnalyseOutage(Status("planner_worker", "planner_worker_0", 100.4),
                                              rounds, "planner_worker_0", 75);
  ASSERT_TRUE(row) << row.error().message;
  EXPECT_EQ(row->kind, "planner_worker");
  EXPECT_EQ(row->cause, "signal SIGKILL");
  ASSERT_TRUE(row->time_to_ready);
  EXPECT_NEAR(*row->time_to_ready, 0.3, 1e-9);
  EXPECT_NEAR(*row->outage, 0.4, 1e-9);
  EXPECT_EQ(row->rounds, 5);
  EXPECT_EQ(row->rounds_in_outage, 2);
  EXPECT_EQ(row->fallbacks_in_outage, 2);
  EXPECT_EQ(row->degraded_in_outage, 1) << "only the recovery lost to the outage";
  EXPECT_EQ(row->unequal_before_kill, 0);
  EXPECT_NEAR(row->max_wait_in_outage_ms, 76.0, 1e-9);
  EXPECT_EQ(row->over_deadline, 0);
  ASSERT_TRUE(row->first_equal_after_ready);
  EXPECT_NEAR(*row->first_equal_after_ready, 0.05, 1e-9);
  EXPECT_EQ(row->unequal_after_ready, 0);
  EXPECT_TRUE(OutageMisses(*row, 75).empty());
}

TEST(OutageReportTest, TheTargetsNameEachMiss) {
  // A worker outage in which a round got no command and one waited 90 ms, never ready again.
  const json rounds =
      Rounds(json::array({Round(100.1, nullptr, "lost", 0), Round(102.2, 90000, "fallback", 0)}));
  const Result<OutageRow> worker = AnalyseOutage(
      Status("planner_worker", "planner_worker_3", nullptr), rounds, "planner_worker_3", 75);
  ASSERT_TRUE(worker);
  EXPECT_EQ(worker->without_command, 1);
  EXPECT_EQ(worker->without_command_in_outage, 1);
  EXPECT_EQ(worker->over_deadline, 1);
  const std::vector<std::string> misses = OutageMisses(*worker, 75);
  ASSERT_EQ(misses.size(), 4u);
  EXPECT_EQ(misses[0], "planner_worker_3: its replacement never said READY=1");
  EXPECT_EQ(misses[1], "planner_worker_3: 1 rounds without a KneeCommand while only it was down");
  EXPECT_EQ(misses[2], "planner_worker_3: 1 rounds waited longer than 85 ms");
  EXPECT_EQ(misses[3], "planner_worker_3: no decision after the restart equals the in-process one");
  // The same lost round while the arbiter is down is what an arbiter outage costs; ready after
  // 2.5 s is too slow.
  const json arbiter_rounds =
      Rounds(json::array({Round(100.1, nullptr, "lost", 0), Round(102.7, 1000, "fallback", 0)}));
  const Result<OutageRow> arbiter =
      AnalyseOutage(Status("arbiter", "arbiter_0", 102.6), arbiter_rounds, "arbiter_0", 75);
  ASSERT_TRUE(arbiter);
  const std::vector<std::string> arbiter_misses = OutageMisses(*arbiter, 75);
  ASSERT_EQ(arbiter_misses.size(), 1u);
  EXPECT_EQ(arbiter_misses[0], "arbiter_0: respawn to ready 2.500 s > 2 s");
}

TEST(OutageReportTest, BadInputIsRefusedNamingWhatIsMissing) {
  const json rounds = Rounds(json::array({Round(99.0, 1000, "fallback", 7)}));
  EXPECT_EQ(
      AnalyseOutage(Status("arbiter", "arbiter_0", 100.5), rounds, "nobody_0", 75).error().message,
      "status file: no process nobody_0");
  EXPECT_EQ(
      AnalyseOutage(Status("arbiter", "arbiter_0", 100.5), rounds, "other_0", 75).error().message,
      "status file: other_0 was never restarted");
  EXPECT_EQ(
      AnalyseOutage(Status("arbiter", "arbiter_0", 100.5), rounds, "arbiter_0", 75).error().message,
      "rounds file: no in-process decision for step 0, K_h 7");
  EXPECT_FALSE(AnalyseOutage(json::object(), rounds, "arbiter_0", 75));
  // A field of the wrong type is an error naming the file kind, not an exception.
  json bad = Status("arbiter", "arbiter_0", 100.5);
  bad["processes"][1]["restarts"][0]["exited_unix_s"] = "soon";
  const Result<OutageRow> malformed = AnalyseOutage(bad, rounds, "arbiter_0", 75);
  ASSERT_FALSE(malformed);
  EXPECT_TRUE(malformed.error().message.starts_with("arbiter_0: malformed status or rounds file: "))
      << malformed.error().message;
}

json Pass(int plans, int recovered, int without, int transport) {
  return {{"trials", 100},
          {"recovered", recovered},
          {"recovery_plans", plans},
          {"without_command", without},
          {"causes", {{"transport", transport}}}};
}

TEST(OutageReportTest, TheExperimentPassAfterTheRespawnMustMatchTheUndisturbedRun) {
  const json baseline = json::array({Pass(5, 5, 0, 0), Pass(5, 5, 0, 0)});
  const Result<ExperimentOutageRow> tracker = AnalyseExperimentOutage(
      Status("knee_tracker", "knee_tracker_0", 100.3),
      json::array({Pass(5, 4, 0, 1), Pass(5, 5, 0, 0)}), baseline, "knee_tracker_0");
  ASSERT_TRUE(tracker) << tracker.error().message;
  EXPECT_TRUE(ExperimentOutageMisses(*tracker).empty()) << "a trial lost in the outage is its cost";
  const Result<ExperimentOutageRow> worse = AnalyseExperimentOutage(
      Status("planner_worker", "planner_worker_0", 100.3),
      json::array({Pass(5, 5, 1, 0), Pass(4, 4, 0, 0)}), baseline, "planner_worker_0");
  ASSERT_TRUE(worse);
  const std::vector<std::string> misses = ExperimentOutageMisses(*worse);
  ASSERT_EQ(misses.size(), 2u);
  EXPECT_EQ(misses[0], "planner_worker_0: 1 stumbles without a KneeCommand while only it was down");
  EXPECT_EQ(
      misses[1],
      "planner_worker_0: the pass after the respawn had 4 recovery plans, the undisturbed run 5");
  EXPECT_FALSE(AnalyseExperimentOutage(Status("arbiter", "arbiter_0", 100.3),
                                       json::array({Pass(5, 5, 0, 0)}), baseline, "arbiter_0"))
      << "a pass count unlike the baseline's";
}

}  // namespace
}  // namespace triprtd::bench
