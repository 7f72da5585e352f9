// triprtd_outage_report: the outage study's table from the runs tools/bench/outage.sh made
// (README.md, "Outage study"). Each --run names the killed instance, the launcher's status
// file and the bench's rounds file of one run.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "outage_report.h"
#include "triprtd/common/file_io.h"

namespace {

triprtd::Result<nlohmann::json> ReadJson(const std::string& file) {
  std::ifstream in(file);
  if (!in) return triprtd::Fail(file + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    return triprtd::Fail(file + ": not JSON: " + e.what());
  }
}

int Refuse(const std::string& message) {
  std::fprintf(stderr, "triprtd_outage_report: %s\n", message.c_str());
  return 2;
}

struct Run {
  std::string instance;
  nlohmann::json status, data;
};

// "INSTANCE,STATUS_JSON,DATA_JSON".
triprtd::Result<Run> ParseRun(const std::string& text, const std::string& flag) {
  const std::size_t a = text.find(',');
  const std::size_t b = a == std::string::npos ? a : text.find(',', a + 1);
  if (b == std::string::npos)
    return triprtd::Fail(flag + " " + text + ": expected INSTANCE,STATUS,DATA");
  Run run{text.substr(0, a), {}, {}};
  triprtd::Result<nlohmann::json> status = ReadJson(text.substr(a + 1, b - a - 1));
  if (!status) return std::unexpected(status.error());
  triprtd::Result<nlohmann::json> data = ReadJson(text.substr(b + 1));
  if (!data) return std::unexpected(data.error());
  run.status = std::move(*status);
  run.data = std::move(*data);
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace triprtd;
  CLI::App app{"TRIP-RTD outage study: the table of one SIGKILLed process per run"};
  std::vector<std::string> runs;
  std::string out_dir = "out/report_outage", setup;
  double deadline_ms = 75;
  app.add_option("--run", runs, "INSTANCE,STATUS_JSON,ROUNDS_JSON of one run (repeatable)")
      ->required();
  std::vector<std::string> experiment_runs;
  std::string baseline_file;
  app.add_option("--experiment-run", experiment_runs,
                 "INSTANCE,STATUS_JSON,REALTIME_JSON of one real-time experiment run (repeatable; "
                 "needs --experiment-baseline)");
  app.add_option("--experiment-baseline", baseline_file,
                 "realtime.json of the same experiment with nothing killed");
  app.add_option("--deadline-ms", deadline_ms, "The arbiter's planning deadline of the runs [ms]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--setup", setup, "A paragraph for the report: what ran, on what machine");
  app.add_option("--out", out_dir, "Folder for outage.json and outage.md")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::vector<bench::OutageRow> rows;
  for (const std::string& run : runs) {
    Result<Run> r = ParseRun(run, "--run");
    if (!r) return Refuse(r.error().message);
    Result<bench::OutageRow> row =
        bench::AnalyseOutage(r->status, r->data, r->instance, deadline_ms);
    if (!row) return Refuse("--run " + run + ": " + row.error().message);
    rows.push_back(*row);
  }
  std::vector<bench::ExperimentOutageRow> experiment;
  if (!experiment_runs.empty()) {
    if (baseline_file.empty()) return Refuse("--experiment-run needs --experiment-baseline");
    Result<nlohmann::json> baseline = ReadJson(baseline_file);
    if (!baseline) return Refuse(baseline.error().message);
    for (const std::string& run : experiment_runs) {
      Result<Run> r = ParseRun(run, "--experiment-run");
      if (!r) return Refuse(r.error().message);
      Result<bench::ExperimentOutageRow> row =
          bench::AnalyseExperimentOutage(r->status, r->data, *baseline, r->instance);
      if (!row) return Refuse("--experiment-run " + run + ": " + row.error().message);
      experiment.push_back(*row);
    }
  }
  std::filesystem::create_directories(out_dir);
  const std::string md = bench::OutageMarkdown(rows, deadline_ms, setup) +
                         (experiment.empty() ? "" : bench::ExperimentOutageMarkdown(experiment));
  const nlohmann::json j = bench::OutageJson(rows, deadline_ms, experiment);
  for (const auto& [name, text] :
       {std::pair<std::string, std::string>{"outage.json", j.dump(2) + "\n"}, {"outage.md", md}}) {
    if (Result<void> ok = WriteFileAtomically(std::filesystem::path(out_dir) / name, text); !ok) {
      std::fprintf(stderr, "triprtd_outage_report: %s\n", ok.error().message.c_str());
      return 1;
    }
  }
  std::printf("%s", md.c_str());
  bool met = true;
  for (const bench::OutageRow& r : rows) met = met && bench::OutageMisses(r, deadline_ms).empty();
  for (const bench::ExperimentOutageRow& r : experiment)
    met = met && bench::ExperimentOutageMisses(r).empty();
  return met ? 0 : 1;
}
