#include "record_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace triprtd::replay {
namespace {

std::uint64_t CountOf(const TopicCounts& counts, const std::string& topic) {
  const auto it = counts.find(topic);
  return it == counts.end() ? 0 : it->second;
}

// The middle value (the upper middle of an even count); `values` is not empty.
double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// `value` with `digits` decimals, the way the report has always printed them.
std::string Fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

double Ratio(double a, double b) {
  return b > 0 ? a / b : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

Result<SimulatorCounts> SimulatorCountsFromReport(const nlohmann::json& report) {
  const nlohmann::json* deployment =
      report.contains("deployment") ? &report["deployment"] : nullptr;
  if (deployment == nullptr || !deployment->contains("messages"))
    return Fail("not a DDS report: no deployment.messages (written by triprtd_simulator)");
  SimulatorCounts out;
  try {
    const nlohmann::json& messages = (*deployment)["messages"];
    messages.at("written_by_simulator").get_to(out.written);
    messages.at("taken_by_simulator").get_to(out.taken);
    const bool real_time = deployment->contains("real_time") && !(*deployment)["real_time"].empty();
    if (!real_time) out.rounds = deployment->at("rounds").get<std::uint64_t>();
  } catch (const nlohmann::json::exception& error) {
    return Fail(std::string("deployment: ") + error.what());
  }
  return out;
}

std::vector<AccountingRow> AccountMessages(const SimulatorCounts& sent, const TopicCounts& recorded,
                                           int workers) {
  std::vector<AccountingRow> rows;
  const auto row = [&](const std::string& topic, std::string rule, std::uint64_t expected,
                       bool at_least) {
    const std::uint64_t got = CountOf(recorded, topic);
    rows.push_back(
        {topic, std::move(rule), expected, got, at_least ? got >= expected : got == expected});
  };
  for (const auto& [topic, n] : sent.written) row(topic, "written by the simulator", n, false);
  for (const auto& [topic, n] : sent.taken)
    row(topic, "taken by the simulator (at least)", n, true);
  if (sent.rounds) row("StumbleEvent", "one per planning round", *sent.rounds, false);
  const std::uint64_t events = CountOf(recorded, "StumbleEvent");
  for (const char* topic : {"HumanPrediction", "KneeCommand"})
    row(topic, "one per StumbleEvent", events, false);
  // The workers join each round themselves (DESIGN.md §5): one result per K̄p per round, and
  // no PlanRequest on the way.
  row("PlanRequest", "none: the workers read the round's inputs themselves", 0, false);
  row("PlanResult", std::to_string(workers) + " workers × StumbleEvent",
      static_cast<std::uint64_t>(workers) * events, false);
  return rows;
}

int FailedRows(const std::vector<AccountingRow>& rows) {
  return static_cast<int>(
      std::count_if(rows.begin(), rows.end(), [](const AccountingRow& r) { return !r.holds; }));
}

Throughput RecorderThroughput(const std::map<std::string, RecordedTopicStats>& topics,
                              double recorder_cpu_s) {
  Throughput t;
  t.cpu_s = recorder_cpu_s;
  if (topics.empty()) return t;
  std::uint64_t first = std::numeric_limits<std::uint64_t>::max(), last = 0;
  for (const auto& [name, s] : topics) {
    t.messages += s.messages;
    t.payload_bytes += s.bytes;
    first = std::min(first, s.first_ns);
    last = std::max(last, s.last_ns);
  }
  t.seconds = static_cast<double>(last - first) * 1e-9;
  t.msgs_per_s = Ratio(static_cast<double>(t.messages), t.seconds);
  t.mb_per_s = Ratio(static_cast<double>(t.payload_bytes) * 1e-6, t.seconds);
  return t;
}

Result<Overhead> SummariseOverhead(const std::vector<OverheadRun>& runs) {
  std::vector<double> wall[2], cpu[2], tick[2], recorder;
  for (const OverheadRun& r : runs) {
    const int v = r.with_recorder ? 1 : 0;
    wall[v].push_back(r.wall_s);
    cpu[v].push_back(r.cpu_s);
    tick[v].push_back(r.tick_median_us);
    if (r.with_recorder) recorder.push_back(r.recorder_cpu_s);
  }
  if (wall[0].empty() || wall[1].empty())
    return Fail("the overhead needs runs with and without the recorder");
  Overhead o;
  o.without_wall_s = Median(wall[0]);
  o.with_wall_s = Median(wall[1]);
  o.without_cpu_s = Median(cpu[0]);
  o.with_cpu_s = Median(cpu[1]);
  o.recorder_cpu_s = Median(recorder);
  o.without_tick_us = Median(tick[0]);
  o.with_tick_us = Median(tick[1]);
  return o;
}

bool RecordReport::RoundtripIdentical() const {
  return !roundtrip.empty() && std::all_of(roundtrip.begin(), roundtrip.end(),
                                           [](const TopicComparison& t) { return t.equal; });
}

nlohmann::json RecordJson(const RecordReport& r) {
  nlohmann::json accounting = nlohmann::json::array();
  for (const AccountingRow& row : r.accounting) {
    accounting.push_back({{"topic", row.topic},
                          {"rule", row.rule},
                          {"expected", row.expected},
                          {"recorded", row.recorded},
                          {"holds", row.holds}});
  }
  nlohmann::json roundtrip_topics = nlohmann::json::object();
  for (const TopicComparison& t : r.roundtrip) {
    roundtrip_topics[t.topic] = {{"recorded", t.messages_a},
                                 {"replayed_and_recorded", t.messages_b},
                                 {"identical", t.equal},
                                 {"keyed", t.keyed}};
  }
  nlohmann::json runs = nlohmann::json::array();
  for (const OverheadRun& run : r.overhead_runs) {
    runs.push_back({{"variant", run.with_recorder ? "with" : "without"},
                    {"wall_s", run.wall_s},
                    {"cpu_s", run.cpu_s},
                    {"recorder_cpu_s", run.recorder_cpu_s},
                    {"tick_median_us", run.tick_median_us}});
  }
  const Throughput& t = r.throughput;
  const Overhead& o = r.overhead;
  return {{"recording",
           {{"path", r.recording.path},
            {"messages", r.recording.messages},
            {"duration_s", r.recording.duration_s},
            {"chunks", r.recording.chunks},
            {"file_bytes", r.recording.file_bytes}}},
          {"sent_against_recorded", accounting},
          {"topics_with_sent_not_recorded", FailedRows(r.accounting)},
          {"reference_reader", r.reference_reader},
          {"roundtrip", r.RoundtripIdentical() ? "identical payloads on every topic"
                                               : "DIFFERENT (see roundtrip_topics)"},
          {"roundtrip_topics", roundtrip_topics},
          {"throughput",
           {{"messages", t.messages},
            {"payload_bytes", t.payload_bytes},
            {"seconds", t.seconds},
            {"msgs_per_s", t.msgs_per_s},
            {"mb_per_s", t.mb_per_s},
            {"cpu_s", t.cpu_s}}},
          {"overhead",
           {{"without_wall_s", o.without_wall_s},
            {"with_wall_s", o.with_wall_s},
            {"without_cpu_s", o.without_cpu_s},
            {"with_cpu_s", o.with_cpu_s},
            {"recorder_cpu_s", o.recorder_cpu_s},
            {"without_tick_us", o.without_tick_us},
            {"with_tick_us", o.with_tick_us}}},
          {"overhead_runs", runs}};
}

std::string RecordMarkdown(const RecordReport& r) {
  std::ostringstream md;
  const RecordingSummary& rec = r.recording;
  md << "## Record and replay\n\n"
     << "The full experiment through the deployment, recorded by `triprtd_recorder` (every "
        "topic, zstd chunks):\n"
     << rec.messages << " messages in " << rec.chunks << " chunks over " << Fixed(rec.duration_s, 1)
     << " s, " << rec.file_bytes / 1000000 << " MB (" << rec.path << ").\n\n"
     << "| topic | expected count | expected | recorded | holds |\n|---|---|---|---|---|\n";
  for (const AccountingRow& row : r.accounting) {
    md << "| " << row.topic << " | " << row.rule << " | " << row.expected << " | " << row.recorded
       << " | " << (row.holds ? "yes" : "NO") << " |\n";
  }
  const RecorderRun& rr = r.recorder;
  md << "\n- The recorder during that run: " << Fixed(rr.cpu_s, 1) << " s CPU in "
     << Fixed(rr.wall_s, 0) << " s (" << Fixed(100 * Ratio(rr.cpu_s, rr.wall_s), 0)
     << " % of one core), " << rr.recorded << " of " << rr.received
     << " received samples recorded.\n"
     << "- Reference MCAP reader (@mcap/core 2.2.2, indexed and streamed, CRCs checked): **"
     << r.reference_reader << "**.\n"
     << "- Round trip (replayed as fast as possible, recorded again): **";
  if (r.RoundtripIdentical()) {
    md << "identical payloads on every topic";
  } else {
    md << "DIFFERENT on";
    for (const TopicComparison& t : r.roundtrip) {
      if (!t.equal) md << " " << t.topic << " (" << t.messages_a << " → " << t.messages_b << ")";
    }
  }
  const Throughput& t = r.throughput;
  md << "**.\n- Recorder throughput during the round trip: " << t.messages << " messages in "
     << Fixed(t.seconds, 2) << " s = **" << Fixed(t.msgs_per_s, 0) << " messages/s, "
     << Fixed(t.mb_per_s, 2) << " MB/s** of payload (recorder CPU " << Fixed(t.cpu_s, 1)
     << " s).\n";
  const Overhead& o = r.overhead;
  const std::size_t with_runs =
      static_cast<std::size_t>(std::count_if(r.overhead_runs.begin(), r.overhead_runs.end(),
                                             [](const OverheadRun& x) { return x.with_recorder; }));
  md << "- CPU overhead on a short experiment (deploy/system/short_experiment.yaml; median of "
     << with_runs << " alternated runs of each): wall " << Fixed(o.without_wall_s, 1)
     << " s without, " << Fixed(o.with_wall_s, 1) << " s with the recorder (×"
     << Fixed(Ratio(o.with_wall_s, o.without_wall_s), 2) << "); CPU of all processes "
     << Fixed(o.without_cpu_s, 1) << " s → " << Fixed(o.with_cpu_s, 1) << " s (×"
     << Fixed(Ratio(o.with_cpu_s, o.without_cpu_s), 2) << "); the recorder itself "
     << Fixed(o.recorder_cpu_s, 2) << " s; lockstep tick median " << Fixed(o.without_tick_us, 0)
     << " → " << Fixed(o.with_tick_us, 0) << " µs.\n";
  return md.str();
}

}  // namespace triprtd::replay
