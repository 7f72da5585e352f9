#include "latency_rounds.h"

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <ctime>
#include <thread>

#include "readiness.h"
#include "triprtd/experiment/experiment.h"
#include "wire_state.h"
#include "wire_status.h"

namespace triprtd::bench {
namespace {

using Clock = std::chrono::steady_clock;

double Us(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

const transport::EndpointOptions kPing{"LatencyPing", std::string(transport::kReliableKeepLast)};
const transport::EndpointOptions kPong{"LatencyPong", std::string(transport::kReliableKeepLast)};

template <typename T>
std::vector<T> TakeIf(std::optional<transport::Reader<T>>& reader) {
  return reader ? reader->Take() : std::vector<T>{};
}

}  // namespace

Result<RoundClient> RoundClient::Create(const transport::Participant& participant, bool breakdown,
                                        bool count_results) {
  RoundClient c;
  c.breakdown_ = breakdown;
  auto events = transport::Writer<StumbleEvent>::Create(participant);
  auto commands = transport::Reader<KneeCommand>::Create(participant);
  if (!events || !commands) return Fail("endpoints not created");
  c.events_.emplace(std::move(*events));
  c.commands_.emplace(std::move(*commands));
  if (breakdown) {
    auto p = transport::Reader<HumanPrediction>::Create(participant);
    if (!p) return Fail("endpoints not created");
    c.predictions_seen_.emplace(std::move(*p));
  }
  if (breakdown || count_results) {
    auto r = transport::Reader<PlanResult>::Create(participant);
    if (!r) return Fail("endpoints not created");
    c.results_seen_.emplace(std::move(*r));
  }
  // Above every earlier run's ids (the arbiter ignores a repeated id).
  c.next_id_ = (static_cast<std::uint64_t>(std::time(nullptr)) << 20) + (1u << 19);
  return c;
}

Result<void> RoundClient::AwaitDeployment(const transport::Participant& participant,
                                          int worker_processes, transport::StopSignal* stop) {
  if (!events_->WaitForMatched(2 + worker_processes, std::chrono::seconds(20)) ||
      !commands_->WaitForMatched(1, std::chrono::seconds(20))) {
    return Fail("no arbiter, human_prediction and " + std::to_string(worker_processes) +
                " planner_worker processes matched within 20 s (is the deployment running?)");
  }
  const std::vector<services::HealthyNeed> needs{
      {"arbiter", 1}, {"human_prediction", 1}, {"planner_worker", worker_processes}};
  if (Result<void> ok =
          services::WaitForHealthy(participant, needs, std::chrono::seconds(20), stop);
      !ok) {
    return Fail("deployment " + ok.error().message);
  }
  return {};
}

RoundSeries RoundClient::Run(const services::Bundle& bundle, const Series& series) {
  const auto& fits = bundle.planning->fits();
  const int steps = static_cast<int>(fits.size());
  const bool breakdown = breakdown_;
  RoundSeries out;
  const std::uint64_t first_measured = next_id_ + 1 + static_cast<std::uint64_t>(series.warmup);
  // Late results of a round come in during the next; each is counted once, by its id.
  auto count = [&](const PlanResult& r) {
    if (r.request_id() >= first_measured) {
      ++out.result_statuses[planner::ToString(services::PlanStatusFromWire(r.status()))];
    }
  };
  std::printf("latency_bench: %d rounds (+%d warm-up) %s\n", series.count, series.warmup,
              series.what);
  std::fflush(stdout);  // a log file is block-buffered: a watcher times its kill by this line
  for (int i = 0; i < series.warmup + series.count; ++i) {
    if (series.gap.count() > 0 && i > 0) std::this_thread::sleep_for(series.gap);
    const int s = i % steps, ih = (i / steps) % series.workers;
    const reach::Subinterval kh = reach::UniformSubinterval(ih, series.workers);
    const std::uint64_t id = ++next_id_;
    const StumbleEvent e = services::ToStumbleEvent(
        fits[s].onset_state, static_cast<std::uint32_t>(i), id, s, 0.0, kh.lo, kh.hi, kh.mid());
    const bool measured = i >= series.warmup;
    RoundRecord record;
    record.round = i;
    record.request_id = id;
    record.step = s;
    record.kh_index = ih;
    record.sent_unix_s =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    const auto t0 = Clock::now();
    (void)events_->Write(e);
    bool got = false;
    double t_first = -1, t_last = -1, t_prediction = -1;
    int results_in = 0;
    while (!got && Clock::now() - t0 < std::chrono::seconds(2)) {
      commands_->WaitFor(breakdown ? std::chrono::microseconds(200)
                                   : std::chrono::microseconds(100000));
      for (const HumanPrediction& p : TakeIf(predictions_seen_)) {
        if (p.request_id() == id && t_prediction < 0) t_prediction = Us(t0, Clock::now());
      }
      for (const PlanResult& r : breakdown ? TakeIf(results_seen_) : std::vector<PlanResult>{}) {
        count(r);
        if (r.request_id() != id) continue;
        if (measured) {
          out.worker_reach_us.push_back(r.reach_us());
          out.worker_total_us.push_back(r.total_us());
        }
        t_last = Us(t0, Clock::now());
        if (results_in++ == 0) t_first = t_last;
      }
      for (const KneeCommand& c : commands_->Take()) {
        if (c.request_id() != id) continue;
        got = true;
        if (!measured) continue;
        out.e2e.push_back(Us(t0, Clock::now()));
        record.e2e_us = out.e2e.back();
        record.mode = c.mode() == KNEE_RECOVERY ? RoundRecord::kRecovery : RoundRecord::kFallback;
        record.kp_star = c.kp_star();
        record.kp_index = c.kp_subinterval();
        record.reason = c.reason().to_string();
        out.fallbacks += c.mode() != KNEE_RECOVERY;
        if (t_prediction >= 0) out.to_prediction.push_back(t_prediction);
        if (t_first >= 0) out.to_first_result.push_back(t_first);
        if (t_last >= 0) out.to_last_result.push_back(t_last);
      }
    }
    if (!breakdown) {
      for (const PlanResult& r : TakeIf(results_seen_)) count(r);
    }
    out.lost += !got && measured;
    if (measured) out.rounds.push_back(std::move(record));
    if (series.monitor != nullptr && measured && (i + 1 - series.warmup) % series.window == 0)
      series.monitor->Sample();
    if ((i + 1) % 200 == 0) {
      std::printf("  %d/%d\n", i + 1, series.warmup + series.count);
      std::fflush(stdout);
    }
  }
  return out;
}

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

std::vector<double> BareRoundTrips(const services::ServiceRuntime& rt,
                                   const services::ServiceOptions& options, const char* argv0,
                                   int pings) {
  std::vector<double> bare;
  const pid_t child = fork();
  if (child == 0) {
    std::vector<std::string> args{argv0,           "--echo",       "--profile",
                                  options.profile, "--domain",     std::to_string(options.domain),
                                  "--bundle",      options.bundle, "--config",
                                  options.config};
    if (!options.profiles.empty()) args.insert(args.end(), {"--profiles", options.profiles});
    for (const std::string& f : options.extra_profiles)
      args.insert(args.end(), {"--extra-profiles", f});
    std::vector<char*> c;
    for (std::string& a : args) c.push_back(a.data());
    c.push_back(nullptr);
    execv("/proc/self/exe", c.data());
    _exit(127);
  }
  {
    auto ping = transport::Writer<KneeTorque>::Create(*rt.participant, kPing);
    auto pong = transport::Reader<KneeTorque>::Create(*rt.participant, kPong);
    if (ping && pong && ping->WaitForMatched(1, std::chrono::seconds(20)) &&
        pong->WaitForMatched(1, std::chrono::seconds(20))) {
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
  return bare;
}

std::vector<InProcessDecision> InProcessDecisions(const services::Bundle& bundle, int workers) {
  const auto& fits = bundle.planning->fits();
  experiment::ExperimentSettings exact;
  exact.ipopt = false;
  exact.subintervals = workers;
  exact.safety = bundle.planning->safety().DefaultRequest();  // the workers' --safety auto
  std::vector<InProcessDecision> out;
  for (int s = 0; s < static_cast<int>(fits.size()); ++s) {
    const experiment::StepLengthInputs in{
        &bundle.GaitOf(s), &fits[s], &bundle.planning->target_sets()[s], {}, {}};
    for (int ih = 0; ih < workers; ++ih) {
      experiment::KhResult r;
      r.step = s;
      r.k_h_index = ih;
      r.k_h = reach::UniformSubinterval(ih, workers);
      experiment::PlanInProcess(bundle.planning->reach(), &bundle.planning->safety(), in,
                                fits[s].onset_state.q, exact, &r);
      out.push_back({s, ih, r.feasible, r.k_p, r.feasible ? r.k_p_index : -1});
    }
  }
  return out;
}

std::vector<double> SequentialInProcess(const services::Bundle& bundle, int requests, int workers,
                                        bool ipopt, double ipopt_deadline_s, int* deadlines) {
  const auto& fits = bundle.planning->fits();
  const int steps = static_cast<int>(fits.size());
  std::vector<experiment::StepLengthInputs> inputs;
  for (int s = 0; s < steps; ++s) {
    inputs.push_back({&bundle.GaitOf(s), &fits[s], &bundle.planning->target_sets()[s], {}, {}});
  }
  experiment::ExperimentSettings exact;
  exact.ipopt = ipopt;
  exact.ipopt_settings.deadline = ipopt_deadline_s;
  exact.subintervals = workers;
  exact.safety = bundle.planning->safety().DefaultRequest();
  std::vector<double> sequential;
  for (int i = 0; i < requests; ++i) {
    experiment::KhResult r;
    r.step = i % steps;
    r.k_h_index = (i / steps) % workers;
    r.k_h = reach::UniformSubinterval(r.k_h_index, workers);
    const auto t0 = Clock::now();
    experiment::PlanInProcess(bundle.planning->reach(), &bundle.planning->safety(), inputs[r.step],
                              fits[r.step].onset_state.q, exact, &r);
    // With Ipopt the exact path runs beside it: its own sum is the one that counts.
    sequential.push_back(ipopt ? r.ipopt_total_us : Us(t0, Clock::now()));
    if (deadlines != nullptr) *deadlines += r.ipopt_deadlines;
  }
  return sequential;
}

}  // namespace triprtd::bench
