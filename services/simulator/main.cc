// triprtd_simulator: the paper's experiment through the DDS deployment (README.md). Drives
// every planning round (StumbleEvent → … → KneeCommand) and runs each TRIP-RTD trial in
// lockstep with the knee_tracker; writes the same report as `triprtd_experiment --in-process`.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "dds_link.h"
#include "deployment_report.h"
#include "readiness.h"
#include "service_support.h"
#include "triprtd/common/file_io.h"
#include "triprtd/common/rng.h"

int main(int argc, char** argv) {
  using namespace triprtd;
  CLI::App app{"TRIP-RTD simulator: runs the paper's experiment through the DDS deployment (deterministic mode: "
               "simulated time is frozen while the deployment plans)"};
  services::ServiceOptions options;
  services::AddServiceOptions(app, &options);
  experiment::ExperimentSettings settings;
  settings.ipopt = false;  // the workers solve; the in-process run compares Ipopt
  services::DdsExperimentLink::Settings link;
  std::string out_dir = "out/report_dds";
  bool compare = false;
  int plan_timeout_ms = 5000, tick_timeout_ms = 2000, discovery_s = 20;
  app.add_option("--out", out_dir, "Folder for report.json and report.md")->capture_default_str();
  app.add_option("--recorders", link.recorders,
                 "Recorders in the deployment: also wait for their readers of StumbleEvent, SensorState and "
                 "TrialOutcome before the first round")
      ->capture_default_str()->check(CLI::Range(0, 8));
  std::string await_healthy;
  app.add_option("--await-healthy", await_healthy,
                 "Before the first round, wait until Health shows these services serving (they say OK once their "
                 "inputs have a writer): service[*count],... (default: arbiter,human_prediction,knee_tracker,"
                 "planner_worker*WORKERS, and recorder*RECORDERS with --recorders; empty: do not wait)");
  app.add_option("--workers", link.workers, "Planner workers, one per K_p subinterval")->capture_default_str()->check(CLI::Range(1, 64));
  app.add_option("--sampled", settings.sampled_k_h, "Sampled k_h per feasible K_h")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--audit", settings.audit_k_h, "Audit k_h per feasible K_h (ends included)")->capture_default_str()->check(CLI::Range(2, 1000));
  app.add_option("--oracle-grid", settings.oracle_grid, "k_p values of the oracle per K_h (0: none; simulated in this process)")->capture_default_str();
  app.add_option("--seed", settings.seed, "Seed of the sampled k_h")->capture_default_str();
  app.add_option("--plan-timeout-ms", plan_timeout_ms, "Wait for a round's KneeCommand [ms]")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--tick-timeout-ms", tick_timeout_ms, "Wait for a tick's KneeTorque [ms]")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--discovery-timeout-s", discovery_s, "Wait for the deployment to be matched [s]")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--only-step-lengths", settings.only_steps, "Only these step-length indices (a short run)")
      ->check(CLI::Range(0, 99));
  app.add_option("--only-k-h", settings.only_k_h, "Only these K_h indices of each step length (a shorter run)")
      ->check(CLI::Range(0, 99));
  app.add_flag("--compare-in-process", compare, "Also plan every K_h in this process and compare the decisions");
  std::vector<int> latencies;
  bool real_time_only = false;
  app.add_option("--real-time-latencies", latencies,
                 "Real-time mode: after the deterministic run, one stumble per K_h with simulated time running with "
                 "the wall clock and the plan applied this many ms after it arrives (e.g. 0 10 50 100)")
      ->check(CLI::Range(0, 10000));
  app.add_flag("--real-time-only", real_time_only, "Skip the deterministic run (needs --real-time-latencies)");
  if (std::optional<int> rc = services::ParseArguments(app, argc, argv, "simulator")) return *rc;
  settings.subintervals = link.workers;
  link.plan_timeout = std::chrono::milliseconds(plan_timeout_ms);
  link.tick_timeout = std::chrono::milliseconds(tick_timeout_ms);
  link.discovery_timeout = std::chrono::seconds(discovery_s);

  Result<services::Bundle> bundle = services::LoadBundle(options);
  if (!bundle) return services::Refuse("simulator", bundle.error().message);
  settings.trial = bundle->config.stumble_run;
  settings.trial.friction_utilisation = 1.0;  // trials are judged at the full μ, as in process
  link.trial = settings.trial;
  Result<services::ServiceRuntime> rt = services::StartService(options, "simulator");
  if (!rt) return services::Refuse("simulator", rt.error().message);
  const biped::BipedModel& model = bundle->planning->model();
  auto dds = services::DdsExperimentLink::Create(*rt->participant, model, link);
  if (!dds) return services::Refuse("simulator", dds.error().message);
  std::printf("simulator: waiting for the deployment (domain %u, profile %s, %d workers)\n", options.domain,
              options.profile.c_str(), link.workers);
  std::fflush(stdout);
  if (Result<void> ok = (*dds)->WaitForSystem(); !ok) return services::Refuse("simulator", ok.error().message);
  if (!app.count("--await-healthy")) {
    await_healthy = "arbiter,human_prediction,knee_tracker,planner_worker*" + std::to_string(link.workers);
    // A recorder says OK once its readers have the deployment's writers (--await-writers).
    if (link.recorders > 0) await_healthy += ",recorder*" + std::to_string(link.recorders);
  }
  Result<std::vector<services::HealthyNeed>> needs = services::ParseHealthyNeeds(await_healthy);
  if (!needs) return services::Refuse("simulator", "--await-healthy: " + needs.error().message);
  if (Result<void> ok = services::WaitForHealthy(*rt->participant, *needs, link.discovery_timeout, rt->stop.get()); !ok) {
    return services::Refuse("simulator", "deployment " + ok.error().message);
  }
  rt->health->SetState(HEALTH_OK, "running the experiment");

  std::vector<experiment::StepLengthInputs> steps;
  const auto& fits = bundle->planning->fits();
  for (int s = 0; s < static_cast<int>(fits.size()); ++s) {
    steps.push_back({&bundle->GaitOf(s), &fits[s], &bundle->planning->target_sets()[s],
                     offline::ToeCatchFor(bundle->config, fits[s].step_length),
                     offline::KneeTrackingFor(bundle->config, fits[s].step_length)});
  }
  std::printf("simulator: %zu step lengths x %d K_h through the deployment, %d sampled + %d audit k_h, oracle over %d k_p\n",
              steps.size(), settings.subintervals, settings.sampled_k_h, settings.audit_k_h, settings.oracle_grid);
  std::fflush(stdout);
  std::string real_time_md;
  nlohmann::json real_time_json = nlohmann::json::array();
  if (!latencies.empty()) {
    Rng rng = MakeRng(settings.seed, 7);
    struct Stumble {
      int s, ih;
      double k_h;
    };
    std::vector<Stumble> k_hs;  // the same stumbles at every latency
    for (int s = 0; s < static_cast<int>(steps.size()); ++s) {
      if (!settings.only_steps.empty() &&
          std::find(settings.only_steps.begin(), settings.only_steps.end(), s) == settings.only_steps.end()) {
        continue;
      }
      for (int ih = 0; ih < settings.subintervals; ++ih) {
        const reach::Subinterval kh = reach::UniformSubinterval(ih, settings.subintervals);
        k_hs.push_back({s, ih, UniformScalar(&rng, kh.lo, kh.hi)});
      }
    }
    int nominal_ok = 0;
    for (const Stumble& x : k_hs) {
      nominal_ok += stumble::SimulateStumble(model, *steps[x.s].gait, steps[x.s].toe_catch,
                                             stumble::StumbleSpec::Nominal(x.k_h), settings.trial).recovered;
    }
    real_time_md = "\n## Real-time mode\n\nOne stumble per K̄h (" + std::to_string(k_hs.size()) +
                   "), k_h drawn in it; simulated time runs with the wall clock from the catch, the knee is nominal "
                   "until the plan arrives and the added latency has passed. Nominal knee throughout: " +
                   std::to_string(nominal_ok) + " / " + std::to_string(k_hs.size()) + " recover.\n\n"
                   "Falls by cause: with the plan applied from the catch (planned), with a fallback command (nominal), "
                   "or with the plan late or never applied (transport: the latency, a missing command, or ticks the "
                   "tracker answered without the plan).\n\n"
                   "| added latency [ms] | recovered | fell: planned / nominal / transport | with a recovery plan | without a KneeCommand | ticks without the plan asked for | plan applied after the catch, median [ms] | max [ms] |\n|---|---|---|---|---|---|---|---|\n";
    for (int latency : latencies) {
      int ok = 0, planned = 0, without = 0, lagging_ticks = 0;
      std::vector<std::uint64_t> without_ids;
      std::map<experiment::TrialCause, int> causes;
      std::vector<double> applied;
      for (const Stumble& x : k_hs) {
        const auto o = (*dds)->RealTimeTrial(steps[x.s], x.s, reach::UniformSubinterval(x.ih, settings.subintervals),
                                             x.k_h, std::chrono::milliseconds(latency));
        ok += o.recovered;
        planned += o.recovery_command;
        without += !o.command_received;
        if (!o.command_received) without_ids.push_back(o.request_id);
        lagging_ticks += o.ticks_plan_not_applied;
        ++causes[o.cause];
        if (o.plan_applied_after_ms >= 0) applied.push_back(o.plan_applied_after_ms);
      }
      using experiment::TrialCause;
      std::sort(applied.begin(), applied.end());
      const double median = applied.empty() ? 0 : applied[applied.size() / 2];
      const double max = applied.empty() ? 0 : applied.back();
      char line[256];
      std::snprintf(line, sizeof line, "| %d | %d / %zu | %d / %d / %d | %d | %d | %d | %.1f | %.1f |\n", latency, ok,
                    k_hs.size(), causes[TrialCause::kFellPlanned], causes[TrialCause::kFellNominal],
                    causes[TrialCause::kTransport], planned, without, lagging_ticks, median, max);
      real_time_md += line;
      nlohmann::json by_cause = nlohmann::json::object();
      for (const TrialCause c : experiment::kTrialCauses) by_cause[std::string(experiment::ToString(c))] = causes[c];
      real_time_json.push_back({{"added_latency_ms", latency}, {"trials", k_hs.size()}, {"recovered", ok},
                                {"causes", by_cause}, {"ticks_plan_not_applied", lagging_ticks},
                                {"requests_without_command", without_ids},
                                {"recovery_plans", planned}, {"without_command", without}, {"plan_applied_median_ms", median}, {"plan_applied_max_ms", max},
                                {"nominal_knee_recovered", nominal_ok}});
      std::printf("simulator: real time, +%d ms: %d / %zu recovered\n", latency, ok, k_hs.size());
      std::fflush(stdout);
    }
  }
  // Before this process goes: a datagram lost under load is repaired only while its writer
  // lives, and a recorder must get every sample written (replay.record once recorded 26 of 27
  // TrialOutcomes under CI load). A sample whose DATA and piggybacked heartbeat were lost
  // together waits for the next periodic heartbeat (Fast DDS's default, 3 s): hence 5 s.
  // Normally everything is acknowledged already and this returns at once.
  auto deliver_everything = [&] {
    for (const std::string& topic : (*dds)->WaitForAcknowledgments(std::chrono::seconds(5))) {
      spdlog::warn("simulator: not every reader acknowledged {} within 5 s", topic);
    }
  };
  if (real_time_only) {
    deliver_everything();
    std::filesystem::create_directories(out_dir);
    (void)WriteFileAtomically(std::filesystem::path(out_dir) / "realtime.md", real_time_md);
    (void)WriteFileAtomically(std::filesystem::path(out_dir) / "realtime.json", real_time_json.dump(2) + "\n");
    std::printf("%s", real_time_md.c_str());
    return 0;
  }
  bool interrupted = false;
  const experiment::ExperimentResult result = experiment::RunExperiment(
      model, steps, settings,
      [&](int done, int total) {
        if (rt->stop->stop_requested() && !interrupted) {
          interrupted = true;
          spdlog::warn("simulator: stop requested; finishing the current K_h and writing what was done is not "
                       "supported — the run is abandoned");
        }
        if (done % 10 == 0 || done == total) {
          std::printf("  %d/%d K_h done\n", done, total);
          std::fflush(stdout);
        }
      },
      (*dds)->Backends());
  if (interrupted) return 130;
  deliver_everything();

  services::DeploymentSummary summary = services::Summarise(**dds, result);
  if (compare) services::CompareWithInProcess(model, steps, settings, **dds, result, &summary);
  std::filesystem::create_directories(out_dir);
  nlohmann::json json = nlohmann::json::parse(experiment::ReportJson(result, settings));
  json["deployment"] = services::ToJson(summary);
  if (!latencies.empty()) json["deployment"]["real_time"] = real_time_json;
  const std::string md = experiment::ReportMarkdown(result, settings) + services::ToMarkdown(summary) + real_time_md;
  for (const auto& [name, text] : {std::pair{"report.json", json.dump(2) + "\n"}, std::pair{"report.md", md}}) {
    if (Result<void> ok = WriteFileAtomically(std::filesystem::path(out_dir) / name, text); !ok) {
      return services::Refuse("simulator", ok.error().message);
    }
  }
  std::printf("%s", md.c_str());
  std::printf("wrote %s/report.json, %s/report.md\n", out_dir.c_str(), out_dir.c_str());
  return summary.decisions_compared > 0 && summary.decisions_equal != summary.decisions_compared ? 1 : 0;
}
