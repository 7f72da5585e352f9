// triprtd_latency_bench: stumble event → knee command, end to end over DDS through a running
// deployment (prediction, N planner workers, arbiter), beside the bare DDS round trip between
// two processes and the sequential in-process planner on the same rounds. Prints medians and
// p99 and the ratios, and writes latency.json / latency.md (README.md).
#include <cstdio>
#include <filesystem>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "latency_report.h"
#include "latency_rounds.h"
#include "service_support.h"
#include "soak_monitor.h"
#include "triprtd/common/file_io.h"

namespace triprtd::bench {
namespace {

struct BenchOptions {
  services::ServiceOptions service;
  int requests = 1000, warmup = 50, workers = 10, worker_processes = 0, pings = 2000, gap_ms = 20,
      back_to_back = 1000, window = 1000;
  std::string solver = "exact";
  double ipopt_deadline_ms = 75.0;
  bool compare_decisions = true, count_results = false;
  std::string out_dir = "out/report_dds", note, launch_status, rounds_file;
  bool echo = false, breakdown = false, soak = false;
  double max_rss_growth_pct = 5.0, max_p99_ratio = 1.5;
};

void AddOptions(CLI::App& app, BenchOptions* o) {
  services::AddServiceOptions(app, &o->service);
  app.add_flag("--breakdown", o->breakdown,
               "Also watch each round's HumanPrediction and PlanResults, and print "
               "where the time goes "
               "(its polling adds load: the end-to-end figures are then not the benchmark's)");
  app.add_option("--requests", o->requests, "Planning rounds measured")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--warmup", o->warmup, "Rounds before measuring")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  app.add_option("--gap-ms", o->gap_ms,
                 "Pause between a round's KneeCommand and the next StumbleEvent [ms], so that each "
                 "stumble meets an "
                 "idle deployment as in use (stumbles come at most once a step); 0 = back to back")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000));
  app.add_option("--back-to-back", o->back_to_back,
                 "Also measure this many rounds back to back (the saturated case; 0 = no; only "
                 "with --gap-ms > 0)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  app.add_option("--pings", o->pings, "Bare DDS round trips measured")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--workers", o->workers, "Planner workers in the deployment")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--worker-processes", o->worker_processes,
                 "planner_worker processes hosting the workers (0: one per worker)")
      ->capture_default_str()
      ->check(CLI::Range(0, 64));
  app.add_option("--solver", o->solver,
                 "The deployment's solver: the sequential in-process baseline runs the same")
      ->capture_default_str()
      ->check(CLI::IsMember({"exact", "ipopt"}));
  app.add_option("--ipopt-deadline-ms", o->ipopt_deadline_ms,
                 "CPU-time budget of each Ipopt subproblem in the sequential baseline [ms]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_flag("--compare-decisions,!--no-compare-decisions", o->compare_decisions,
               "Count the rounds whose command equals the in-process planner's decision (exact "
               "path only)")
      ->capture_default_str();
  app.add_flag("--count-results", o->count_results,
               "Also read every PlanResult and count them by status (one more reader: only where "
               "the statuses matter, e.g. Ipopt's deadline expiries)");
  app.add_option("--out", o->out_dir, "Folder for latency.json and latency.md")
      ->capture_default_str();
  app.add_option("--note", o->note,
                 "A sentence for the report, under its title (e.g. that the workers plan nothing: "
                 "the floor run)");
  app.add_flag("--echo", o->echo, "Internal: run as the echo process of the bare round trip");
  app.add_option("--window", o->window,
                 "Requests per window of the soak view (p99 per window, RSS at each end)")
      ->capture_default_str()
      ->check(CLI::Range(10, 1000000));
  app.add_option(
         "--launch-status", o->launch_status,
         "The launcher's --status-file: also sample the RSS of every process of the deployment")
      ->check(CLI::ExistingFile);
  app.add_option("--rounds-file", o->rounds_file,
                 "Also write every measured round (its send time, what came back, the in-process "
                 "planner's decision for it) to this JSON file: the outage study's evidence");
  app.add_flag("--soak", o->soak,
               "Fail (exit 1) if a process's RSS grows by more than --max-rss-growth-pct from the "
               "first window's end "
               "to the last's, or the last window's p99 exceeds --max-p99-ratio times the first's");
  app.add_option("--max-rss-growth-pct", o->max_rss_growth_pct, "Soak limit on RSS growth [%]")
      ->capture_default_str();
  app.add_option("--max-p99-ratio", o->max_p99_ratio,
                 "Soak limit on p99(last window) / p99(first window)")
      ->capture_default_str();
}

nlohmann::json RoundsJson(const char* what, const RoundSeries& series) {
  nlohmann::json rounds = nlohmann::json::array();
  for (const RoundRecord& r : series.rounds) {
    static constexpr const char* kModes[] = {"recovery", "fallback", "lost"};
    rounds.push_back({{"round", r.round},
                      {"request_id", r.request_id},
                      {"step", r.step},
                      {"kh_index", r.kh_index},
                      {"sent_unix_s", r.sent_unix_s},
                      {"e2e_us", r.mode == RoundRecord::kLost ? nlohmann::json(nullptr)
                                                              : nlohmann::json(r.e2e_us)},
                      {"mode", kModes[r.mode]},
                      {"kp_star", r.kp_star},
                      {"kp_index", r.kp_index},
                      {"reason", r.reason}});
  }
  return {{"what", what}, {"rounds", std::move(rounds)}};
}

// Every measured round beside the in-process planner's decision for its (step, K̄h).
Result<void> WriteRounds(const BenchOptions& o, const services::Bundle& bundle,
                         const LatencyRun& run) {
  nlohmann::json in_process = nlohmann::json::array();
  for (const InProcessDecision& d : InProcessDecisions(bundle, o.workers)) {
    in_process.push_back({{"step", d.step},
                          {"kh_index", d.kh_index},
                          {"mode", d.recovery ? "recovery" : "fallback"},
                          {"kp_star", d.kp_star},
                          {"kp_index", d.kp_index}});
  }
  nlohmann::json series = nlohmann::json::array({RoundsJson("spaced", run.spaced)});
  if (!run.packed.rounds.empty()) series.push_back(RoundsJson("back_to_back", run.packed));
  const nlohmann::json j{{"workers", o.workers},
                         {"gap_ms", o.gap_ms},
                         {"series", std::move(series)},
                         {"in_process", std::move(in_process)}};
  return WriteFileAtomically(o.rounds_file, j.dump(1) + "\n");
}

// Rounds whose command is the in-process planner's decision for its (step, K̄h): the same mode,
// and for a recovery the same K̄p and the same k_p* bit for bit.
int SameDecisions(const RoundSeries& series, const std::vector<InProcessDecision>& reference,
                  int workers) {
  int same = 0;
  for (const RoundRecord& r : series.rounds) {
    const InProcessDecision& d =
        reference.at(static_cast<std::size_t>(r.step * workers + r.kh_index));
    if (r.mode == RoundRecord::kLost) continue;
    const bool recovery = r.mode == RoundRecord::kRecovery;
    same += recovery == d.recovery &&
            (!recovery || (r.kp_index == d.kp_index && r.kp_star == d.kp_star));
  }
  return same;
}

Result<void> Write(const BenchOptions& o, const LatencyReport& report) {
  std::filesystem::create_directories(o.out_dir);
  if (auto ok = WriteFileAtomically(std::filesystem::path(o.out_dir) / "latency.json",
                                    report.json.dump(2) + "\n");
      !ok) {
    return ok;
  }
  return WriteFileAtomically(std::filesystem::path(o.out_dir) / "latency.md", report.markdown);
}

}  // namespace
}  // namespace triprtd::bench

int main(int argc, char** argv) {
  using namespace triprtd;
  using namespace triprtd::bench;
  CLI::App app{
      "TRIP-RTD latency benchmark: stumble event -> knee command over the running DDS deployment"};
  BenchOptions o;
  AddOptions(app, &o);
  if (std::optional<int> rc = services::ParseArguments(app, argc, argv, "latency_bench"))
    return *rc;
  if (o.echo) return RunEcho(o.service);
  if (o.note.size() > 1000) {
    return services::Refuse(
        "latency_bench", "--note: at most 1000 characters, got " + std::to_string(o.note.size()));
  }
  Result<services::Bundle> bundle = services::LoadBundle(o.service);
  if (!bundle) return services::Refuse("latency_bench", bundle.error().message);
  auto rt = services::StartService(o.service, "latency_bench");
  if (!rt) return services::Refuse("latency_bench", rt.error().message);
  Result<RoundClient> client = RoundClient::Create(*rt->participant, o.breakdown, o.count_results);
  if (!client) return services::Refuse("latency_bench", client.error().message);
  const int processes = o.worker_processes > 0 ? o.worker_processes : o.workers;
  if (Result<void> ok = client->AwaitDeployment(*rt->participant, processes, rt->stop.get()); !ok) {
    return services::Refuse("latency_bench", ok.error().message);
  }
  services::SoakMonitor monitor = services::SoakMonitor::SelfOnly();
  if (!o.launch_status.empty()) {
    auto m = services::SoakMonitor::FromLaunchStatus(o.launch_status);
    if (!m) return services::Refuse("latency_bench", m.error().message);
    monitor = std::move(*m);
  }
  LatencyRun run;
  run.requests = o.requests;
  run.gap_ms = o.gap_ms;
  run.workers = o.workers;
  run.worker_processes = processes;
  run.solver = o.solver;
  run.window = o.window;
  run.profile = o.service.profile;
  run.note = o.note;
  run.max_rss_growth_pct = o.max_rss_growth_pct;
  run.max_p99_ratio = o.max_p99_ratio;
  const std::string spaced = "through the deployment, " + std::to_string(o.gap_ms) + " ms apart";
  if (o.soak) monitor.SampleStart();
  run.spaced =
      client->Run(*bundle, {spaced.c_str(), o.requests, o.warmup,
                            std::chrono::milliseconds(o.gap_ms), o.workers, &monitor, o.window});
  if (o.back_to_back > 0 && o.gap_ms > 0) {
    run.packed = client->Run(
        *bundle, {"back to back", o.back_to_back, o.warmup, {}, o.workers, nullptr, o.window});
  }
  run.bare = BareRoundTrips(*rt, o.service, argv[0], o.pings);
  run.sequential = SequentialInProcess(*bundle, o.requests, o.workers, o.solver == "ipopt",
                                       1e-3 * o.ipopt_deadline_ms, &run.sequential_deadlines);
  if (o.compare_decisions && o.solver == "exact") {
    const std::vector<InProcessDecision> reference = InProcessDecisions(*bundle, o.workers);
    run.same_decisions = SameDecisions(run.spaced, reference, o.workers);
    if (!run.packed.rounds.empty())
      run.same_decisions_back_to_back = SameDecisions(run.packed, reference, o.workers);
  }
  if (o.breakdown) PrintBreakdown(run);
  const LatencyReport report = MakeLatencyReport(run, monitor);
  (void)Write(o, report);
  if (!o.rounds_file.empty()) {
    if (Result<void> ok = WriteRounds(o, *bundle, run); !ok) {
      std::fprintf(stderr, "latency_bench: %s\n", ok.error().message.c_str());
      return 1;
    }
  }
  std::printf("%s", report.markdown.c_str());
  for (const std::string& f : report.soak_failures)
    std::printf("latency_bench: soak: %s\n", f.c_str());
  if (o.soak && o.requests < 2 * o.window)
    std::printf("latency_bench: soak: fewer than two windows, nothing compared\n");
  return report.lost == 0 && (!o.soak || report.soak_failures.empty()) ? 0 : 1;
}
