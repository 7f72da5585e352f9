// The record/replay report's logic on synthetic counts whose answers are known by construction.
#include "record_report.h"

#include <gtest/gtest.h>

namespace triprtd::replay {
namespace {

// A consistent run: 4 rounds, 10 workers; the simulator read 38 of the 40 PlanResults.
SimulatorCounts FourRounds() {
  SimulatorCounts sent;
  sent.written = {{"StumbleEvent", 4}, {"SensorState", 900}, {"TrialOutcome", 12}};
  sent.taken = {{"PlanResult", 38}, {"KneeTorque", 900}};
  sent.rounds = 4;
  return sent;
}

TopicCounts Recorded() {
  return {{"StumbleEvent", 4}, {"SensorState", 900}, {"TrialOutcome", 12}, {"HumanPrediction", 4},
          {"PlanResult", 40},  {"KneeCommand", 4},   {"KneeTorque", 901}};
}

const AccountingRow* Row(const std::vector<AccountingRow>& rows, const std::string& topic,
                         const std::string& rule) {
  for (const AccountingRow& r : rows) {
    if (r.topic == topic && r.rule == rule) return &r;
  }
  return nullptr;
}

TEST(AccountMessages, EveryRuleHoldsOnAConsistentRun) {
  const std::vector<AccountingRow> rows = AccountMessages(FourRounds(), Recorded(), 10);
  EXPECT_EQ(FailedRows(rows), 0);
  // 3 written + 2 taken + the round row + 2 per-event + no PlanRequest + PlanResult.
  EXPECT_EQ(rows.size(), 10u);
  const AccountingRow* results = Row(rows, "PlanResult", "10 workers × StumbleEvent");
  ASSERT_NE(results, nullptr);
  EXPECT_EQ(results->expected, 40u);
  const AccountingRow* torques = Row(rows, "KneeTorque", "taken by the simulator (at least)");
  ASSERT_NE(torques, nullptr);
  EXPECT_TRUE(torques->holds);  // 901 recorded >= 900 taken
}

TEST(AccountMessages, EachLossIsCaughtByItsRule) {
  TopicCounts lost_sensor = Recorded();
  lost_sensor["SensorState"] = 899;  // written exactly: one lost
  EXPECT_FALSE(
      Row(AccountMessages(FourRounds(), lost_sensor, 10), "SensorState", "written by the simulator")
          ->holds);
  TopicCounts lost_torque = Recorded();
  lost_torque["KneeTorque"] = 899;  // fewer than the simulator itself read
  EXPECT_FALSE(Row(AccountMessages(FourRounds(), lost_torque, 10), "KneeTorque",
                   "taken by the simulator (at least)")
                   ->holds);
  TopicCounts lost_result = Recorded();
  lost_result["PlanResult"] = 39;
  EXPECT_EQ(FailedRows(AccountMessages(FourRounds(), lost_result, 10)), 1);
  TopicCounts no_command = Recorded();
  no_command.erase("KneeCommand");
  EXPECT_FALSE(
      Row(AccountMessages(FourRounds(), no_command, 10), "KneeCommand", "one per StumbleEvent")
          ->holds);
}

TEST(AccountMessages, RoundsRowOnlyWithoutARealTimePhase) {
  SimulatorCounts sent = FourRounds();
  sent.rounds.reset();
  TopicCounts recorded = Recorded();
  EXPECT_EQ(Row(AccountMessages(sent, recorded, 10), "StumbleEvent", "one per planning round"),
            nullptr);
  sent.rounds = 5;  // a round whose StumbleEvent was never written
  EXPECT_FALSE(
      Row(AccountMessages(sent, recorded, 10), "StumbleEvent", "one per planning round")->holds);
}

TEST(SimulatorCountsFromReport, ReadsTheDeploymentSection) {
  nlohmann::json report = {{"deployment",
                            {{"rounds", 4},
                             {"real_time", nlohmann::json::array()},
                             {"messages",
                              {{"written_by_simulator", {{"StumbleEvent", 4}}},
                               {"taken_by_simulator", {{"PlanResult", 40}}}}}}}};
  Result<SimulatorCounts> counts = SimulatorCountsFromReport(report);
  ASSERT_TRUE(counts) << counts.error().message;
  EXPECT_EQ(counts->written.at("StumbleEvent"), 4u);
  EXPECT_EQ(counts->taken.at("PlanResult"), 40u);
  ASSERT_TRUE(counts->rounds.has_value());
  EXPECT_EQ(*counts->rounds, 4u);

  report["deployment"]["real_time"] = nlohmann::json::array({nlohmann::json::object()});
  counts = SimulatorCountsFromReport(report);
  ASSERT_TRUE(counts);
  EXPECT_FALSE(counts->rounds.has_value());

  report["deployment"]["messages"].erase("taken_by_simulator");
  counts = SimulatorCountsFromReport(report);
  ASSERT_FALSE(counts);
  EXPECT_NE(counts.error().message.find("taken_by_simulator"), std::string::npos)
      << counts.error().message;
  EXPECT_FALSE(SimulatorCountsFromReport(nlohmann::json{{"trials", 3}}));
}

TEST(RecorderThroughput, OverTheSpanOfAllTopics) {
  // 2 s from the first topic's first message to the other's last.
  const std::map<std::string, RecordedTopicStats> topics = {
      {"A", {300, 3'000'000, 1'000'000'000, 2'000'000'000}},
      {"B", {100, 1'000'000, 1'500'000'000, 3'000'000'000}}};
  const Throughput t = RecorderThroughput(topics, 0.25);
  EXPECT_EQ(t.messages, 400u);
  EXPECT_EQ(t.payload_bytes, 4'000'000u);
  EXPECT_DOUBLE_EQ(t.seconds, 2.0);
  EXPECT_DOUBLE_EQ(t.msgs_per_s, 200.0);
  EXPECT_DOUBLE_EQ(t.mb_per_s, 2.0);
  EXPECT_DOUBLE_EQ(t.cpu_s, 0.25);
}

TEST(SummariseOverhead, MediansPerVariant) {
  const std::vector<OverheadRun> runs = {{false, 10, 20, 0, 300}, {true, 12, 25, 1.0, 310},
                                         {false, 30, 21, 0, 290}, {true, 11, 24, 0.8, 305},
                                         {false, 9, 19, 0, 295},  {true, 40, 26, 0.9, 500}};
  Result<Overhead> o = SummariseOverhead(runs);
  ASSERT_TRUE(o) << o.error().message;
  EXPECT_DOUBLE_EQ(o->without_wall_s, 10);  // of 9, 10, 30: an outlier does not move it
  EXPECT_DOUBLE_EQ(o->with_wall_s, 12);
  EXPECT_DOUBLE_EQ(o->without_cpu_s, 20);
  EXPECT_DOUBLE_EQ(o->with_cpu_s, 25);
  EXPECT_DOUBLE_EQ(o->recorder_cpu_s, 0.9);
  EXPECT_DOUBLE_EQ(o->without_tick_us, 295);
  EXPECT_DOUBLE_EQ(o->with_tick_us, 310);
  EXPECT_FALSE(SummariseOverhead({runs[0], runs[2]}));  // no run with the recorder
}

RecordedMessages Messages(std::vector<std::pair<std::string, std::uint8_t>> sent, bool keyed) {
  RecordedMessages r;
  std::map<std::string, int> index;
  for (const auto& [topic, byte] : sent) {
    auto [it, added] = index.try_emplace(topic, static_cast<int>(r.topics.size()));
    if (added) r.topics.push_back({topic, "triprtd::" + topic, keyed && topic == "PlanResult"});
    r.messages.push_back({it->second, 0, 0, {byte}});
  }
  return r;
}

TEST(ComparePayloads, KeyedTopicsAsSetsUnkeyedInOrder) {
  const RecordedMessages a =
      Messages({{"PlanResult", 1}, {"PlanResult", 2}, {"KneeCommand", 7}}, true);
  const RecordedMessages reordered =
      Messages({{"PlanResult", 2}, {"PlanResult", 1}, {"KneeCommand", 7}}, true);
  for (const TopicComparison& t : ComparePayloads(a, reordered)) EXPECT_TRUE(t.equal) << t.topic;

  const RecordedMessages unkeyed_a = Messages({{"SensorState", 1}, {"SensorState", 2}}, false);
  const RecordedMessages unkeyed_b = Messages({{"SensorState", 1}, {"SensorState", 3}}, false);
  const std::vector<TopicComparison> c = ComparePayloads(unkeyed_a, unkeyed_b);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_FALSE(c[0].equal);
  EXPECT_EQ(c[0].first_difference, 1u);

  const RecordedMessages missing = Messages({{"PlanResult", 1}, {"PlanResult", 2}}, true);
  bool command_differs = false;
  for (const TopicComparison& t : ComparePayloads(a, missing)) {
    if (t.topic == "KneeCommand") command_differs = !t.equal && t.messages_b == 0;
  }
  EXPECT_TRUE(command_differs);
}

TEST(RecordReport, MarkdownAndJsonSayWhatFailed) {
  RecordReport r;
  TopicCounts lost = Recorded();
  lost["SensorState"] = 899;
  r.accounting = AccountMessages(FourRounds(), lost, 10);
  r.reference_reader = "accepted";
  r.roundtrip = {{"PlanResult", true, 40, 40, true, 0},
                 {"SensorState", false, 899, 898, false, 898}};
  const std::string md = RecordMarkdown(r);
  EXPECT_NE(md.find("| SensorState | written by the simulator | 900 | 899 | NO |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("DIFFERENT on SensorState (899 → 898)"), std::string::npos) << md;
  const nlohmann::json j = RecordJson(r);
  EXPECT_EQ(j["topics_with_sent_not_recorded"], 1);
  EXPECT_EQ(j["roundtrip_topics"]["SensorState"]["identical"], false);
  EXPECT_FALSE(r.RoundtripIdentical());
  r.roundtrip.pop_back();
  EXPECT_TRUE(r.RoundtripIdentical());
  EXPECT_EQ(RecordJson(r)["roundtrip"], "identical payloads on every topic");
}

}  // namespace
}  // namespace triprtd::replay
