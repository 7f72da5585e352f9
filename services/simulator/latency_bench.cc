// triprtd_latency_bench: stumble event → knee command, end to end over DDS through a running
// deployment (prediction, N planner workers, arbiter), beside the bare DDS round trip between
// two processes and the sequential in-process planner on the same rounds. Prints medians and
// p99 and the ratios, and writes latency.json / latency.md (README.md).
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "deployment_report.h"
#include "readiness.h"
#include "service_support.h"
#include "soak_monitor.h"
#include "wire_state.h"
#include "triprtd/common/file_io.h"
#include "triprtd/transport/endpoint.h"

namespace {

using namespace triprtd;
using Clock = std::chrono::steady_clock;

double Us(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

const transport::EndpointOptions kPing{"LatencyPing", std::string(transport::kReliableKeepLast)};
const transport::EndpointOptions kPong{"LatencyPong", std::string(transport::kReliableKeepLast)};

// The echo side of the bare round trip: a second process that sends every ping straight back.
int RunEcho(const services::ServiceOptions& options) {
  auto rt = services::StartService(options, "latency_echo");
  if (!rt) return services::Refuse("latency_bench", rt.error().message);
  auto in = transport::Reader<KneeTorque>::Create(*rt->participant, kPing);
  auto out = transport::Writer<KneeTorque>::Create(*rt->participant, kPong);
  if (!in || !out) return services::Refuse("latency_bench", "echo endpoints not created");
  while (!rt->stop->stop_requested()) {
    if (!in->WaitFor(std::chrono::milliseconds(50))) continue;
    for (const KneeTorque& k : in->Take()) (void)out->Write(k);
  }
  return 0;
}

// One series of planning rounds: end-to-end times and, with --breakdown, the bench's view of
// each hop [µs from the StumbleEvent's write].
struct RoundSeries {
  std::vector<double> e2e, to_request, to_first_result, to_last_result, to_prediction;
  // What the workers say of themselves (PlanResult): the reachable set's composition, and
  // taken from the reader → handed to the writer.
  std::vector<double> worker_reach_us, worker_total_us;
  int fallbacks = 0, lost = 0;
};

services::LatencyStats Stats(std::vector<double> v) { return services::StatsOf(std::move(v)); }

nlohmann::json Json(const services::LatencyStats& s) {
  return {{"count", s.count}, {"median_us", s.median}, {"p99_us", s.p99}, {"max_us", s.max}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"TRIP-RTD latency benchmark: stumble event -> knee command over the running DDS deployment"};
  services::ServiceOptions options;
  services::AddServiceOptions(app, &options);
  int requests = 1000, warmup = 50, workers = 10, pings = 2000;
  std::string out_dir = "out/report_dds";
  bool echo = false, breakdown = false;
  app.add_flag("--breakdown", breakdown,
               "Also watch each round's HumanPrediction, PlanRequest and PlanResults, and print where the time goes "
               "(its polling adds load: the end-to-end figures are then not the benchmark's)");
  app.add_option("--requests", requests, "Planning rounds measured")->capture_default_str()->check(CLI::Range(1, 1000000));
  app.add_option("--warmup", warmup, "Rounds before measuring")->capture_default_str()->check(CLI::Range(0, 100000));
  int gap_ms = 20, back_to_back = 1000;
  app.add_option("--gap-ms", gap_ms,
                 "Pause between a round's KneeCommand and the next StumbleEvent [ms], so that each stumble meets an "
                 "idle deployment as in use (stumbles come at most once a step); 0 = back to back")
      ->capture_default_str()->check(CLI::Range(0, 10000));
  app.add_option("--back-to-back", back_to_back,
                 "Also measure this many rounds back to back (the saturated case; 0 = no; only with --gap-ms > 0)")
      ->capture_default_str()->check(CLI::Range(0, 1000000));
  app.add_option("--pings", pings, "Bare DDS round trips measured")->capture_default_str()->check(CLI::Range(1, 1000000));
  app.add_option("--workers", workers, "Planner workers in the deployment")->capture_default_str()->check(CLI::Range(1, 64));
  app.add_option("--out", out_dir, "Folder for latency.json and latency.md")->capture_default_str();
  std::string note;
  app.add_option("--note", note,
                 "A sentence for the report, under its title (e.g. that the workers plan nothing: the floor run)");
  app.add_flag("--echo", echo, "Internal: run as the echo process of the bare round trip");
  int window = 1000;
  std::string launch_status;
  double max_rss_growth_pct = 5.0, max_p99_ratio = 1.5;
  bool soak = false;
  app.add_option("--window", window, "Requests per window of the soak view (p99 per window, RSS at each end)")
      ->capture_default_str()->check(CLI::Range(10, 1000000));
  app.add_option("--launch-status", launch_status,
                 "The launcher's --status-file: also sample the RSS of every process of the deployment")
      ->check(CLI::ExistingFile);
  app.add_flag("--soak", soak,
               "Fail (exit 1) if a process's RSS grows by more than --max-rss-growth-pct from the first window's end "
               "to the last's, or the last window's p99 exceeds --max-p99-ratio times the first's");
  app.add_option("--max-rss-growth-pct", max_rss_growth_pct, "Soak limit on RSS growth [%]")->capture_default_str();
  app.add_option("--max-p99-ratio", max_p99_ratio, "Soak limit on p99(last window) / p99(first window)")->capture_default_str();
  if (std::optional<int> rc = services::ParseArguments(app, argc, argv, "latency_bench")) return *rc;
  if (echo) return RunEcho(options);
  if (note.size() > 1000) {
    return services::Refuse("latency_bench", "--note: at most 1000 characters, got " + std::to_string(note.size()));
  }

  Result<services::Bundle> bundle = services::LoadBundle(options);
  if (!bundle) return services::Refuse("latency_bench", bundle.error().message);
  auto rt = services::StartService(options, "latency_bench");
  if (!rt) return services::Refuse("latency_bench", rt.error().message);
  auto events = transport::Writer<StumbleEvent>::Create(*rt->participant);
  auto commands = transport::Reader<KneeCommand>::Create(*rt->participant);
  if (!events || !commands) return services::Refuse("latency_bench", "endpoints not created");
  if (!events->WaitForMatched(2, std::chrono::seconds(20)) || !commands->WaitForMatched(1, std::chrono::seconds(20))) {
    return services::Refuse("latency_bench", "no arbiter and human_prediction matched within 20 s (is the deployment running?)");
  }
  // Every planning service says OK once its inputs have a writer (readiness.h).
  const std::vector<services::HealthyNeed> needs{{"arbiter", 1}, {"human_prediction", 1}, {"planner_worker", workers}};
  if (Result<void> ok = services::WaitForHealthy(*rt->participant, needs, std::chrono::seconds(20), rt->stop.get()); !ok) {
    return services::Refuse("latency_bench", "deployment " + ok.error().message);
  }

  const auto& fits = bundle->planning->fits();
  const int steps = static_cast<int>(fits.size());
  std::uint64_t id = (static_cast<std::uint64_t>(std::time(nullptr)) << 20) + (1u << 19);
  // Where the time goes (--breakdown): the bench also watches the round's messages.
  std::optional<transport::Reader<HumanPrediction>> predictions_seen;
  std::optional<transport::Reader<PlanRequest>> requests_seen;
  std::optional<transport::Reader<PlanResult>> results_seen;
  if (breakdown) {
    auto p = transport::Reader<HumanPrediction>::Create(*rt->participant);
    auto q = transport::Reader<PlanRequest>::Create(*rt->participant);
    auto r = transport::Reader<PlanResult>::Create(*rt->participant);
    if (!p || !q || !r) return services::Refuse("latency_bench", "endpoints not created");
    predictions_seen.emplace(std::move(*p));
    requests_seen.emplace(std::move(*q));
    results_seen.emplace(std::move(*r));
  }
  services::SoakMonitor monitor = services::SoakMonitor::SelfOnly();
  if (!launch_status.empty()) {
    auto m = services::SoakMonitor::FromLaunchStatus(launch_status);
    if (!m) return services::Refuse("latency_bench", m.error().message);
    monitor = std::move(*m);
  }
  // One series of planning rounds: `gap` between a round's KneeCommand and the next
  // StumbleEvent. Round i uses step length i mod steps and K̄h (i / steps) mod workers.
  auto run_rounds = [&](const char* what, int count, std::chrono::milliseconds gap, bool sample_soak) {
    RoundSeries out;
    std::printf("latency_bench: %d rounds (+%d warm-up) %s\n", count, warmup, what);
    for (int i = 0; i < warmup + count; ++i) {
      if (gap.count() > 0 && i > 0) std::this_thread::sleep_for(gap);
      const int s = i % steps, ih = (i / steps) % workers;
      const reach::Subinterval kh = reach::UniformSubinterval(ih, workers);
      const StumbleEvent e = services::ToStumbleEvent(fits[s].onset_state, static_cast<std::uint32_t>(i), ++id, s, 0.0,
                                                      kh.lo, kh.hi, kh.mid());
      const auto t0 = Clock::now();
      (void)events->Write(e);
      bool got = false;
      double t_request = -1, t_first = -1, t_last = -1, t_prediction = -1;
      int results_in = 0;
      while (!got && Clock::now() - t0 < std::chrono::seconds(2)) {
        if (!breakdown) {
          commands->WaitFor(std::chrono::milliseconds(100));
        } else {
          commands->WaitFor(std::chrono::microseconds(200));
        }
        for (const HumanPrediction& p : predictions_seen ? predictions_seen->Take() : std::vector<HumanPrediction>{}) {
          if (p.request_id() == id && t_prediction < 0) t_prediction = Us(t0, Clock::now());
        }
        for (const PlanRequest& r : requests_seen ? requests_seen->Take() : std::vector<PlanRequest>{}) {
          if (r.request_id() == id && t_request < 0) t_request = Us(t0, Clock::now());
        }
        for (const PlanResult& r : results_seen ? results_seen->Take() : std::vector<PlanResult>{}) {
          if (r.request_id() != id) continue;
          if (i >= warmup) out.worker_reach_us.push_back(r.reach_us()), out.worker_total_us.push_back(r.total_us());
          t_last = Us(t0, Clock::now());
          if (results_in++ == 0) t_first = t_last;
        }
        for (const KneeCommand& c : commands->Take()) {
          if (c.request_id() != id) continue;
          got = true;
          if (i >= warmup) {
            out.e2e.push_back(Us(t0, Clock::now()));
            out.fallbacks += c.mode() != KNEE_RECOVERY;
            if (t_request >= 0) out.to_request.push_back(t_request);
            if (t_prediction >= 0) out.to_prediction.push_back(t_prediction);
            if (t_first >= 0) out.to_first_result.push_back(t_first);
            if (t_last >= 0) out.to_last_result.push_back(t_last);
          }
        }
      }
      out.lost += !got && i >= warmup;
      if (sample_soak && i >= warmup && (i + 1 - warmup) % window == 0) monitor.Sample();
      if ((i + 1) % 200 == 0) std::printf("  %d/%d\n", i + 1, warmup + count), std::fflush(stdout);
    }
    return out;
  };
  char spaced_what[96];
  std::snprintf(spaced_what, sizeof spaced_what, "through the deployment, %d ms apart", gap_ms);
  if (soak) monitor.SampleStart();
  const RoundSeries spaced = run_rounds(spaced_what, requests, std::chrono::milliseconds(gap_ms), true);
  const RoundSeries packed = back_to_back > 0 && gap_ms > 0
                                 ? run_rounds("back to back", back_to_back, std::chrono::milliseconds(0), false)
                                 : RoundSeries{};

  // The bare round trip between two processes, on the same profile and domain.
  std::vector<double> bare;
  const pid_t child = fork();
  if (child == 0) {
    std::vector<std::string> args{argv[0], "--echo", "--profile", options.profile, "--domain", std::to_string(options.domain),
                                  "--bundle", options.bundle, "--config", options.config};
    if (!options.profiles.empty()) args.insert(args.end(), {"--profiles", options.profiles});
    for (const std::string& f : options.extra_profiles) args.insert(args.end(), {"--extra-profiles", f});
    std::vector<char*> c;
    for (std::string& a : args) c.push_back(a.data());
    c.push_back(nullptr);
    execv("/proc/self/exe", c.data());
    _exit(127);
  }
  {
    auto ping = transport::Writer<KneeTorque>::Create(*rt->participant, kPing);
    auto pong = transport::Reader<KneeTorque>::Create(*rt->participant, kPong);
    if (ping && pong && ping->WaitForMatched(1, std::chrono::seconds(20)) && pong->WaitForMatched(1, std::chrono::seconds(20))) {
      for (int i = 0; i < pings + 50; ++i) {
        KneeTorque k;
        k.tick(static_cast<std::uint64_t>(i));
        const auto t0 = Clock::now();
        (void)ping->Write(k);
        bool got = false;
        while (!got && Clock::now() - t0 < std::chrono::seconds(1)) {
          pong->WaitFor(std::chrono::milliseconds(100));
          for (const KneeTorque& r : pong->Take()) got |= r.tick() == static_cast<std::uint64_t>(i);
        }
        if (got && i >= 50) bare.push_back(Us(t0, Clock::now()));
      }
    }
  }
  kill(child, SIGTERM);
  waitpid(child, nullptr, 0);

  // The sequential in-process baseline: the same rounds' 10 subproblems one after another.
  std::vector<double> sequential;
  std::vector<experiment::StepLengthInputs> inputs;
  for (int s = 0; s < steps; ++s) {
    inputs.push_back({&bundle->GaitOf(s), &fits[s], &bundle->planning->target_sets()[s], {}, {}});
  }
  experiment::ExperimentSettings exact;
  exact.ipopt = false;
  exact.subintervals = workers;
  for (int i = 0; i < requests; ++i) {
    experiment::KhResult r;
    r.step = i % steps;
    r.k_h_index = (i / steps) % workers;
    r.k_h = reach::UniformSubinterval(r.k_h_index, workers);
    const auto t0 = Clock::now();
    experiment::PlanInProcess(bundle->planning->reach(), inputs[r.step], fits[r.step].onset_state.q, exact, &r);
    sequential.push_back(Us(t0, Clock::now()));
  }

  const services::LatencyStats a = Stats(spaced.e2e), b = Stats(bare), c = Stats(sequential);
  const services::LatencyStats p = Stats(packed.e2e);
  if (breakdown) {
    for (const auto& [name, series] : {std::pair{"spaced", &spaced}, std::pair{"back to back", &packed}}) {
      if (series->e2e.empty()) continue;
      const services::LatencyStats sp = Stats(series->to_prediction), sr = Stats(series->to_request);
      const services::LatencyStats sf = Stats(series->to_first_result), sl = Stats(series->to_last_result);
      std::printf("breakdown, %s (bench's view, medians/p99 µs): event->HumanPrediction %.0f/%.0f, ->PlanRequest "
                  "%.0f/%.0f, ->first PlanResult %.0f/%.0f, ->last PlanResult seen before the command %.0f/%.0f\n",
                  name, sp.median, sp.p99, sr.median, sr.p99, sf.median, sf.p99, sl.median, sl.p99);
      const services::LatencyStats wr = Stats(series->worker_reach_us), wt = Stats(series->worker_total_us);
      std::printf("breakdown, %s (each worker's own view, medians/p99 µs): reachable set %.0f/%.0f, "
                  "request taken -> result written %.0f/%.0f\n",
                  name, wr.median, wr.p99, wt.median, wt.p99);
    }
  }
  const int fallbacks = spaced.fallbacks, lost = spaced.lost + packed.lost;
  nlohmann::json j = {{"end_to_end", Json(a)}, {"gap_ms", gap_ms}, {"end_to_end_back_to_back", Json(p)},
                      {"bare_round_trip", Json(b)}, {"sequential_in_process", Json(c)},
                      {"fallbacks", fallbacks}, {"fallbacks_back_to_back", packed.fallbacks}, {"lost", lost},
                      {"workers", workers}, {"profile", options.profile},
                      {"ratio_end_to_end_over_bare_median", b.median > 0 ? a.median / b.median : 0.0},
                      {"ratio_end_to_end_over_sequential_median", c.median > 0 ? a.median / c.median : 0.0},
                      {"targets", {{"median_us", 2000}, {"p99_us", 5000}}}, {"note", note}};
  const nlohmann::json soak_view = monitor.Json(spaced.e2e, window);
  j["soak"] = soak_view;
  std::vector<std::string> soak_failures;
  if (soak_view["rss_growth_max_pct"].get<double>() > max_rss_growth_pct) {
    soak_failures.push_back("RSS of " + soak_view["rss_growth_max_instance"].get<std::string>() + " grew by " +
                            std::to_string(soak_view["rss_growth_max_pct"].get<double>()) + " %");
  }
  for (const auto& instance : soak_view["gone"]) {
    soak_failures.push_back(instance.get<std::string>() + " exited during the soak");
  }
  if (soak_view.value("p99_last_over_first", 0.0) > max_p99_ratio) {
    soak_failures.push_back("p99 of the last window is " + std::to_string(soak_view["p99_last_over_first"].get<double>()) +
                            " times the first's");
  }
  j["soak"]["limits"] = {{"max_rss_growth_pct", max_rss_growth_pct}, {"max_p99_ratio", max_p99_ratio}};
  j["soak"]["failures"] = soak_failures;
  char packed_row[256] = "";
  if (!packed.e2e.empty()) {
    std::snprintf(packed_row, sizeof packed_row,
                  "| the same, back to back (the next stumble as soon as the command is in) | %d | %.0f | %.0f | %.0f |\n",
                  p.count, p.median, p.p99, p.max);
  }
  const char* why = gap_ms > 0
                        ? "A stumble comes at most once a step (about 1 s), so each one meets an idle deployment; the "
                          "back-to-back row is the saturated case, where the workers not needed for the last decision "
                          "are still busy when the next stumble comes."
                        : "Back to back: the next stumble as soon as the command is in, while the workers not needed "
                          "for the last decision are still busy (the saturated case).";
  char md[4096];  // with a --note of up to 1000 characters
  std::snprintf(md, sizeof md,
                "# Latency: stumble event → knee command over DDS\n\n%s"
                "Profile %s, %d planner workers, this 2-core machine; %d rounds %d ms apart (%d lost, %d explicit "
                "fallbacks). %s\n\n"
                "| | count | median [µs] | p99 [µs] | max [µs] |\n|---|---|---|---|---|\n"
                "| StumbleEvent → KneeCommand (prediction, %d workers, arbiter) | %d | %.0f | %.0f | %.0f |\n"
                "%s"
                "| bare DDS round trip between two processes | %d | %.0f | %.0f | %.0f |\n"
                "| sequential in-process planner, %d subproblems | %d | %.0f | %.0f | %.0f |\n\n"
                "Targets (first row): median ≤ 2000 µs, p99 ≤ 5000 µs. Ratios of medians: end to end / bare round "
                "trip = %.1f, end to end / sequential in process = %.2f.\n",
                note.empty() ? "" : (note + "\n\n").c_str(), options.profile.c_str(), workers, requests, gap_ms, lost, fallbacks, why, workers, a.count, a.median, a.p99,
                a.max, packed_row, b.count, b.median, b.p99, b.max, workers, c.count, c.median, c.p99, c.max,
                b.median > 0 ? a.median / b.median : 0.0, c.median > 0 ? a.median / c.median : 0.0);
  std::filesystem::create_directories(out_dir);
  (void)WriteFileAtomically(std::filesystem::path(out_dir) / "latency.json", j.dump(2) + "\n");
  const std::string soak_md = requests >= 2 * window ? services::SoakMonitor::Markdown(soak_view) : "";
  (void)WriteFileAtomically(std::filesystem::path(out_dir) / "latency.md", md + soak_md);
  std::printf("%s%s", md, soak_md.c_str());
  for (const std::string& f : soak_failures) std::printf("latency_bench: soak: %s\n", f.c_str());
  if (soak && requests < 2 * window) std::printf("latency_bench: soak: fewer than two windows, nothing compared\n");
  return lost == 0 && (!soak || soak_failures.empty()) ? 0 : 1;
}
