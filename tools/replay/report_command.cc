#include "report_command.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "record_report.h"
#include "triprtd/mcap/mcap.h"

namespace triprtd::replay {
namespace {

namespace fs = std::filesystem;

int Refuse(const std::string& message) {
  std::fprintf(stderr, "triprtd_replay: %s\n", message.c_str());
  return 2;
}

Result<nlohmann::json> ReadJson(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return Fail(file.string() + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& error) {
    return Fail(file.string() + ": not JSON (" + error.what() + ")");
  }
}

// A value of a JSON file, the error naming the file and the field.
template <typename T>
Result<T> Field(const nlohmann::json& j, const fs::path& file,
                const nlohmann::json::json_pointer& at) {
  try {
    return j.at(at).get<T>();
  } catch (const nlohmann::json::exception& error) {
    return Fail(file.string() + ": " + at.to_string() + ": " + error.what());
  }
}

struct Recording {
  RecordingSummary summary;
  TopicCounts counts;
};

Result<Recording> ReadRecording(const fs::path& file) {
  auto reader = mcap::Reader::Open(file);
  if (!reader) return std::unexpected(reader.error());
  auto info = reader->ReadInfo();
  if (!info) return std::unexpected(info.error());
  Recording out;
  const mcap::Statistics& st = info->statistics;
  out.summary.path = file.string();
  out.summary.messages = st.message_count;
  out.summary.chunks = st.chunk_count;
  std::error_code ec;
  out.summary.file_bytes = fs::file_size(file, ec);
  out.summary.duration_s =
      st.message_count > 0
          ? static_cast<double>(st.message_end_time_ns - st.message_start_time_ns) * 1e-9
          : 0.0;
  for (const mcap::Channel& c : info->channels) {
    const auto n = st.channel_message_counts.find(c.id);
    out.counts[c.topic] += n == st.channel_message_counts.end() ? 0 : n->second;
  }
  return out;
}

Result<std::vector<AccountingRow>> Account(const fs::path& deployment_report,
                                           const TopicCounts& recorded, int workers) {
  Result<nlohmann::json> report = ReadJson(deployment_report);
  if (!report) return std::unexpected(report.error());
  Result<SimulatorCounts> sent = SimulatorCountsFromReport(*report);
  if (!sent) return Fail(deployment_report.string() + ": " + sent.error().message);
  return AccountMessages(*sent, recorded, workers);
}

void PrintRows(const std::vector<AccountingRow>& rows) {
  std::printf("%-16s %-34s %10s %10s  %s\n", "topic", "expected count", "expected", "recorded",
              "holds");
  for (const AccountingRow& r : rows) {
    std::printf("%-16s %-34s %10llu %10llu  %s\n", r.topic.c_str(), r.rule.c_str(),
                static_cast<unsigned long long>(r.expected),
                static_cast<unsigned long long>(r.recorded), r.holds ? "yes" : "NO");
  }
  std::printf("sent against recorded: %d checks fail\n", FailedRows(rows));
}

// DIR of one short run: the launcher's status.json, the driver's report_short/report.json and,
// with the recorder, recordings/experiment_recorder.json.
Result<OverheadRun> ReadOverheadRun(const std::string& spec) {
  const std::size_t eq = spec.find('=');
  const std::string variant = spec.substr(0, eq);
  if (eq == std::string::npos || (variant != "with" && variant != "without"))
    return Fail("--overhead-run '" + spec + "': expected with=DIR or without=DIR");
  const fs::path dir = spec.substr(eq + 1);
  OverheadRun run;
  run.with_recorder = variant == "with";
  const fs::path status_file = dir / "status.json";
  Result<nlohmann::json> status = ReadJson(status_file);
  if (!status) return std::unexpected(status.error());
  const fs::path report_file = dir / "report_short" / "report.json";
  Result<nlohmann::json> report = ReadJson(report_file);
  if (!report) return std::unexpected(report.error());
  using P = nlohmann::json::json_pointer;
  Result<double> wall = Field<double>(*status, status_file, P("/wall_s"));
  Result<double> cpu = Field<double>(*status, status_file, P("/children_cpu_s"));
  Result<double> tick =
      Field<double>(*report, report_file, P("/deployment/tick_round_trip/median_us"));
  for (const Result<double>* r : {&wall, &cpu, &tick}) {
    if (!*r) return std::unexpected(r->error());
  }
  run.wall_s = *wall;
  run.cpu_s = *cpu;
  run.tick_median_us = *tick;
  if (run.with_recorder) {
    const fs::path stats_file = dir / "recordings" / "experiment_recorder.json";
    Result<nlohmann::json> stats = ReadJson(stats_file);
    if (!stats) return std::unexpected(stats.error());
    Result<double> recorder_cpu = Field<double>(*stats, stats_file, P("/cpu_s"));
    if (!recorder_cpu) return std::unexpected(recorder_cpu.error());
    run.recorder_cpu_s = *recorder_cpu;
  }
  return run;
}

}  // namespace

struct ReportCommands::Options {
  CLI::App* account = nullptr;
  CLI::App* report = nullptr;
  std::string recording, deployment_report, recorder_stats, reference_reader, roundtrip,
      roundtrip_stats, out;
  std::vector<std::string> overhead_runs;
  int workers = 10;
  bool json = false;
};

ReportCommands::ReportCommands(CLI::App& app) : o_(std::make_unique<Options>()) {
  Options& o = *o_;
  o.account = app.add_subcommand(
      "account",
      "Sent against recorded: the recording's counts per topic against the simulator's DDS "
      "report and what the round protocol implies (exit 1 if a check fails)");
  o.account->add_option("recording", o.recording, "MCAP file of the deployment run")
      ->required()
      ->check(CLI::ExistingFile);
  o.account
      ->add_option("--deployment-report", o.deployment_report,
                   "the simulator's report.json of the same run")
      ->required()
      ->check(CLI::ExistingFile);
  o.account->add_option("--workers", o.workers, "planner workers of the run")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  o.account->add_flag("--json", o.json, "print JSON instead of a table");

  o.report = app.add_subcommand(
      "report",
      "The main job's record/replay report (record.json, record.md; exit 1 if a sample was "
      "not recorded or the round trip differs)");
  o.report->add_option("--recording", o.recording, "MCAP file of the full experiment")
      ->required()
      ->check(CLI::ExistingFile);
  o.report
      ->add_option("--deployment-report", o.deployment_report,
                   "the simulator's report.json of that run")
      ->required()
      ->check(CLI::ExistingFile);
  o.report
      ->add_option("--recorder-stats", o.recorder_stats, "the recorder's --stats-file of that run")
      ->required()
      ->check(CLI::ExistingFile);
  o.report
      ->add_option("--reference-reader", o.reference_reader,
                   "what the reference MCAP reader said (tools/mcap_check)")
      ->required();
  o.report->add_option("--roundtrip", o.roundtrip, "the recording replayed and recorded again")
      ->required()
      ->check(CLI::ExistingFile);
  o.report->add_option("--roundtrip-stats", o.roundtrip_stats, "that re-recording's --stats-file")
      ->required()
      ->check(CLI::ExistingFile);
  o.report
      ->add_option("--overhead-run", o.overhead_runs,
                   "with=DIR or without=DIR: a short run's folder (status.json, "
                   "report_short/report.json, recordings/experiment_recorder.json)")
      ->required();
  o.report->add_option("--workers", o.workers, "planner workers of the runs")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  o.report->add_option("--out", o.out, "folder for record.json and record.md")->required();
}

ReportCommands::~ReportCommands() = default;

std::optional<int> ReportCommands::RunParsed() const {
  const Options& o = *o_;
  if (!o.account->parsed() && !o.report->parsed()) return std::nullopt;
  Result<Recording> recording = ReadRecording(o.recording);
  if (!recording) return Refuse(recording.error().message);
  Result<std::vector<AccountingRow>> rows =
      Account(o.deployment_report, recording->counts, o.workers);
  if (!rows) return Refuse(rows.error().message);
  if (o.account->parsed()) {
    if (o.json) {
      RecordReport only;
      only.accounting = *rows;
      std::cout << RecordJson(only)["sent_against_recorded"].dump(2) << "\n";
    } else {
      PrintRows(*rows);
    }
    return FailedRows(*rows) == 0 ? 0 : 1;
  }

  RecordReport r;
  r.recording = recording->summary;
  r.accounting = std::move(*rows);
  r.reference_reader = o.reference_reader;
  using P = nlohmann::json::json_pointer;
  Result<nlohmann::json> recorder = ReadJson(o.recorder_stats);
  if (!recorder) return Refuse(recorder.error().message);
  for (const auto& [field, value] :
       {std::pair{"/cpu_s", &r.recorder.cpu_s}, std::pair{"/wall_s", &r.recorder.wall_s}}) {
    Result<double> v = Field<double>(*recorder, o.recorder_stats, P(field));
    if (!v) return Refuse(v.error().message);
    *value = *v;
  }
  for (const auto& [field, value] : {std::pair{"/recorded", &r.recorder.recorded},
                                     std::pair{"/received", &r.recorder.received}}) {
    Result<std::uint64_t> v = Field<std::uint64_t>(*recorder, o.recorder_stats, P(field));
    if (!v) return Refuse(v.error().message);
    *value = *v;
  }

  // The round trip over the recording's own topics: the re-recording adds its recorder's Health.
  Selection selection;
  selection.topic_patterns = {"(?!Health).*"};
  auto recorded = LoadRecordedMessages({o.recording}, selection);
  if (!recorded) return Refuse(recorded.error().message);
  auto replayed = LoadRecordedMessages({o.roundtrip}, selection);
  if (!replayed) return Refuse(replayed.error().message);
  r.roundtrip = ComparePayloads(*recorded, *replayed);

  Result<nlohmann::json> stats = ReadJson(o.roundtrip_stats);
  if (!stats) return Refuse(stats.error().message);
  std::map<std::string, RecordedTopicStats> topics;
  try {
    for (const auto& [name, t] : stats->at("topics").items()) {
      if (name == "Health") continue;
      topics[name] = {t.at("messages").get<std::uint64_t>(), t.at("bytes").get<std::uint64_t>(),
                      t.at("first_ns").get<std::uint64_t>(), t.at("last_ns").get<std::uint64_t>()};
    }
  } catch (const nlohmann::json::exception& error) {
    return Refuse(o.roundtrip_stats + ": topics: " + error.what());
  }
  Result<double> roundtrip_cpu = Field<double>(*stats, o.roundtrip_stats, P("/cpu_s"));
  if (!roundtrip_cpu) return Refuse(roundtrip_cpu.error().message);
  r.throughput = RecorderThroughput(topics, *roundtrip_cpu);

  for (const std::string& spec : o.overhead_runs) {
    Result<OverheadRun> run = ReadOverheadRun(spec);
    if (!run) return Refuse(run.error().message);
    r.overhead_runs.push_back(*run);
  }
  Result<Overhead> overhead = SummariseOverhead(r.overhead_runs);
  if (!overhead) return Refuse(overhead.error().message);
  r.overhead = *overhead;

  std::error_code ec;
  fs::create_directories(o.out, ec);
  const std::string md = RecordMarkdown(r);
  for (const auto& [name, text] :
       {std::pair{std::string("record.json"), RecordJson(r).dump(2) + "\n"},
        std::pair{std::string("record.md"), md}}) {
    const fs::path file = fs::path(o.out) / name;
    std::ofstream out(file);
    out << text;
    out.close();
    if (!out) return Refuse(file.string() + ": cannot write");
  }
  std::cout << md;
  const int lost = FailedRows(r.accounting);
  if (lost > 0) std::fprintf(stderr, "triprtd_replay: %d topics sent but not recorded\n", lost);
  if (!r.RoundtripIdentical()) std::fprintf(stderr, "triprtd_replay: the round trip differs\n");
  return lost == 0 && r.RoundtripIdentical() ? 0 : 1;
}

}  // namespace triprtd::replay
