#pragma once
/// The record/replay report (DESIGN.md §6): what was sent against what was recorded, the
/// round trip, the recorder's throughput and its CPU overhead, as typed results with their
/// JSON and Markdown. Pure: the caller reads the files (report_command.cc) and the launcher
/// measures the runs; nothing here touches DDS or the clock.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "recorded_messages.h"

namespace triprtd::replay {

using TopicCounts = std::map<std::string, std::uint64_t>;

/// What the simulator (the deployment's driver) counted, from its DDS report's `deployment`.
struct SimulatorCounts {
  TopicCounts written;  ///< what it wrote: the recording must hold exactly these
  TopicCounts taken;    ///< what it read: at least these (late PlanResults go unread)
  /// Planning rounds, when every StumbleEvent began one (no real-time phase after the
  /// comparison experiment); then StumbleEvent must equal it.
  std::optional<std::uint64_t> rounds;
};

/// Reads `deployment.messages.{written,taken}_by_simulator`, `deployment.rounds` and
/// `deployment.real_time` of a DDS report; fails naming the missing field.
Result<SimulatorCounts> SimulatorCountsFromReport(const nlohmann::json& report);

struct AccountingRow {
  std::string topic;
  std::string rule;  ///< how the expected count was found, e.g. "written by the simulator"
  std::uint64_t expected = 0;
  std::uint64_t recorded = 0;
  bool holds = false;
};

/// Sent against recorded: exact for what the simulator wrote; at least what it took; one
/// HumanPrediction, PlanRequest and KneeCommand per recorded StumbleEvent, one PlanResult per
/// worker and PlanRequest; and one StumbleEvent per planning round when `sent.rounds` is set.
std::vector<AccountingRow> AccountMessages(const SimulatorCounts& sent, const TopicCounts& recorded,
                                           int workers);
int FailedRows(const std::vector<AccountingRow>& rows);

/// One topic of a recorder's statistics file (services/recorder --stats-file `topics`).
struct RecordedTopicStats {
  std::uint64_t messages = 0, bytes = 0, first_ns = 0, last_ns = 0;
};

struct Throughput {
  std::uint64_t messages = 0, payload_bytes = 0;
  double seconds = 0, msgs_per_s = 0, mb_per_s = 0, cpu_s = 0;
};

/// The recorder's rate over the span of the given topics (Health left out by the caller: the
/// recorder's own heartbeat spans its whole life, not the replay).
Throughput RecorderThroughput(const std::map<std::string, RecordedTopicStats>& topics,
                              double recorder_cpu_s);

/// One short experiment run through the deployment, with or without the recorder.
struct OverheadRun {
  bool with_recorder = false;
  double wall_s = 0;          ///< the launcher's wall time
  double cpu_s = 0;           ///< every process of the run (the launcher's children)
  double recorder_cpu_s = 0;  ///< the recorder's own (0 without it)
  double tick_median_us = 0;  ///< the lockstep tick round trip, from the run's DDS report
};

/// Medians over the runs of each variant (the middle one of an odd count, the upper middle
/// of an even one).
struct Overhead {
  double without_wall_s = 0, with_wall_s = 0, without_cpu_s = 0, with_cpu_s = 0;
  double recorder_cpu_s = 0, without_tick_us = 0, with_tick_us = 0;
};
/// Fails when a variant has no run.
Result<Overhead> SummariseOverhead(const std::vector<OverheadRun>& runs);

struct RecordingSummary {
  std::string path;
  std::uint64_t messages = 0, chunks = 0, file_bytes = 0;
  double duration_s = 0;
};

/// The recorder during the recorded experiment (its --stats-file).
struct RecorderRun {
  double cpu_s = 0, wall_s = 0;
  std::uint64_t recorded = 0, received = 0;
};

struct RecordReport {
  RecordingSummary recording;
  RecorderRun recorder;
  std::vector<AccountingRow> accounting;
  std::string reference_reader;  ///< "accepted", "REFUSED", or why it was not run
  std::vector<TopicComparison> roundtrip;
  Throughput throughput;
  std::vector<OverheadRun> overhead_runs;
  Overhead overhead;

  bool RoundtripIdentical() const;
};

nlohmann::json RecordJson(const RecordReport& report);
std::string RecordMarkdown(const RecordReport& report);

}  // namespace triprtd::replay
