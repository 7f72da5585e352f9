// triprtd_simulator: the paper's experiment through the DDS deployment (services/simulator's
// README). Drives every planning round (StumbleEvent → … → KneeCommand) and runs each TRIP-RTD
// trial in lockstep with the knee_tracker; writes the report triprtd_experiment --in-process
// writes, with the deployment's section (and the real-time study's, if asked).
#include <chrono>
#include <filesystem>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "dds_link.h"
#include "dds_report.h"
#include "deployment_report.h"
#include "protocol_options.h"
#include "readiness.h"
#include "real_time_study.h"
#include "report.h"
#include "robustness_report.h"
#include "service_support.h"
#include "triprtd/common/file_io.h"

namespace triprtd {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct DriverOptions {
  services::ServiceOptions service;
  experiment::ExperimentSettings settings;
  experiment::RobustnessOptions robustness;
  services::DdsExperimentLink::Settings link;
  std::string out_dir = "out/report_dds";
  std::string await_healthy;
  bool await_healthy_given = false;
  bool compare = false, real_time_only = false;
  std::vector<int> latencies;
  int plan_timeout_ms = 5000, tick_timeout_ms = 2000, discovery_s = 20;
  std::string safety = "auto";  ///< what the workers certify (their --safety), for the comparison
};

void AddDriverOptions(CLI::App& app, DriverOptions* o) {
  services::AddServiceOptions(app, &o->service);
  o->settings.ipopt = false;  // the workers solve; the in-process run compares Ipopt
  app.add_option("--out", o->out_dir, "Folder for report.json and report.md")
      ->capture_default_str();
  app.add_option("--recorders", o->link.recorders,
                 "Recorders in the deployment: also wait for their readers of StumbleEvent, "
                 "SensorState, TrialOutcome, WalkerScene and WalkerPlot before the first round")
      ->capture_default_str()
      ->check(CLI::Range(0, 8));
  app.add_option("--scene-hz", o->link.scene_hz,
                 "During trials, write WalkerScene (the stick figure, Foxglove's SceneUpdate) and "
                 "WalkerPlot (joints, knee reference and torque) this often in simulated time "
                 "[Hz]; 0: neither")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option(
      "--await-healthy", o->await_healthy,
      "Before the first round, wait until Health shows these services serving (they say OK once "
      "their inputs have a writer): service[*count],... (default: "
      "arbiter,human_prediction,knee_tracker,"
      "planner_worker*WORKER_PROCESSES, and recorder*RECORDERS with --recorders; empty: do not "
      "wait)");
  app.add_option("--workers", o->link.workers, "Planner workers, one per K_p subinterval")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--worker-processes", o->link.worker_processes,
                 "planner_worker processes hosting the workers (0: one per worker)")
      ->capture_default_str()
      ->check(CLI::Range(0, 64));
  experiment::AddProtocolOptions(app, &o->settings, "0: none; simulated in this process");
  experiment::AddSafetyOption(app, &o->safety);
  experiment::AddRobustnessOptions(app, &o->robustness);
  app.add_option("--plan-timeout-ms", o->plan_timeout_ms, "Wait for a round's KneeCommand [ms]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--tick-timeout-ms", o->tick_timeout_ms, "Wait for a tick's KneeTorque [ms]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--discovery-timeout-s", o->discovery_s,
                 "Wait for the deployment to be matched [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--only-step-lengths", o->settings.only_steps,
                 "Only these step-length indices (a short run)")
      ->check(CLI::Range(0, 99));
  app.add_option("--only-k-h", o->settings.only_k_h,
                 "Only these K_h indices of each step length (a shorter run)")
      ->check(CLI::Range(0, 99));
  app.add_flag("--compare-in-process", o->compare,
               "Also plan every K_h in this process and compare the decisions");
  app.add_option(
         "--real-time-latencies", o->latencies,
         "Real-time mode: after the deterministic run, one stumble per K_h with simulated time "
         "running with "
         "the wall clock and the plan applied this many ms after it arrives (e.g. 0 10 50 100)")
      ->check(CLI::Range(0, 10000));
  app.add_flag("--real-time-only", o->real_time_only,
               "Skip the deterministic run (needs --real-time-latencies)");
}

// Until every service says it serves: a volatile reader that matches after the first round's
// writes would miss them (services/common/readiness.h).
Result<void> AwaitDeployment(services::ServiceRuntime& rt, services::DdsExperimentLink& dds,
                             const DriverOptions& o) {
  std::printf(
      "simulator: waiting for the deployment (domain %u, profile %s, %d workers in %d processes)\n",
      o.service.domain, o.service.profile.c_str(), o.link.workers, o.link.processes());
  std::fflush(stdout);
  if (Result<void> ok = dds.WaitForSystem(); !ok) return ok;
  std::string await = o.await_healthy;
  if (!o.await_healthy_given) {
    await = "arbiter,human_prediction,knee_tracker,planner_worker*" +
            std::to_string(o.link.processes());
    // A recorder says OK once its readers have the deployment's writers (--await-writers).
    if (o.link.recorders > 0) await += ",recorder*" + std::to_string(o.link.recorders);
  }
  Result<std::vector<services::HealthyNeed>> needs = services::ParseHealthyNeeds(await);
  if (!needs) return Fail("--await-healthy: " + needs.error().message);
  if (Result<void> ok = services::WaitForHealthy(*rt.participant, *needs, o.link.discovery_timeout,
                                                 rt.stop.get());
      !ok) {
    return Fail("deployment " + ok.error().message);
  }
  rt.health->SetState(HEALTH_OK, "running the experiment");
  return {};
}

std::vector<experiment::StepLengthInputs> StepsOf(const services::Bundle& bundle) {
  std::vector<experiment::StepLengthInputs> steps;
  const auto& fits = bundle.planning->fits();
  for (int s = 0; s < static_cast<int>(fits.size()); ++s) {
    steps.push_back({&bundle.GaitOf(s), &fits[s], &bundle.planning->target_sets()[s],
                     config::ToeCatchFor(bundle.config, fits[s].step_length),
                     config::KneeTrackingFor(bundle.config, fits[s].step_length)});
  }
  return steps;
}

// Before this process goes: a datagram lost under load is repaired only while its writer
// lives, and a recorder must get every sample written (replay.record once recorded 26 of 27
// TrialOutcomes under CI load). A sample whose DATA and piggybacked heartbeat were lost
// together waits for the next periodic heartbeat (Fast DDS's default, 3 s): hence 5 s.
// Normally everything is acknowledged already and this returns at once.
void DeliverEverything(services::DdsExperimentLink& dds) {
  for (const std::string& topic : dds.WaitForAcknowledgments(std::chrono::seconds(5))) {
    spdlog::warn("simulator: not every reader acknowledged {} within 5 s", topic);
  }
}

Result<void> Write(const std::string& dir, const std::string& name, const std::string& text) {
  std::filesystem::create_directories(dir);
  return WriteFileAtomically(std::filesystem::path(dir) / name, text);
}

// Thrown from the robustness study's progress when a stop is requested: the run is abandoned.
struct StopRequested {};

// The robustness study through the same deployment: its rounds are not kept, so the
// comparison with the in-process planner sees the deterministic run's. None if a stop was
// requested (the run is abandoned).
std::optional<experiment::RobustnessResult> RunRobustnessThrough(
    services::ServiceRuntime& rt, services::DdsExperimentLink& dds, const biped::BipedModel& model,
    const std::vector<experiment::StepLengthInputs>& steps, const DriverOptions& o,
    const experiment::ExperimentResult& result) {
  dds.KeepRounds(false);
  try {
    experiment::RobustnessResult robust = experiment::RunRobustness(
        model, steps, o.settings, o.robustness.settings, result,
        [&, start = std::chrono::steady_clock::now()](int done, int total) {
          if (rt.stop->stop_requested()) throw StopRequested();
          if (done % 10 == 0 || done == total) {
            std::printf("  %d/%d robustness units done (%.1f s)\n", done, total,
                        SecondsSince(start));
            std::fflush(stdout);
          }
        },
        dds.Backends());
    dds.KeepRounds(true);
    return robust;
  } catch (const StopRequested&) {
    spdlog::warn("simulator: stop requested in the robustness study; no report is written");
    return std::nullopt;
  }
}

// The deterministic run (every K̄h, its trials in lockstep) and its report; the exit code (130:
// interrupted, 1: decisions differ from the in-process planner's).
Result<int> RunDeterministic(services::ServiceRuntime& rt, services::DdsExperimentLink& dds,
                             const biped::BipedModel& model,
                             const std::vector<experiment::StepLengthInputs>& steps,
                             const DriverOptions& o, const services::RealTimeStudy& real_time) {
  bool interrupted = false;
  const experiment::ExperimentResult result = experiment::RunExperiment(
      model, steps, o.settings,
      [&, start = std::chrono::steady_clock::now()](int done, int total) {
        if (rt.stop->stop_requested() && !interrupted) {
          interrupted = true;
          spdlog::warn(
              "simulator: stop requested; the run is abandoned (a partial report is not written)");
        }
        if (done % 10 == 0 || done == total) {
          std::printf("  %d/%d K_h done (%.1f s)\n", done, total, SecondsSince(start));
          std::fflush(stdout);
        }
      },
      dds.Backends());
  if (interrupted) return 130;
  std::optional<experiment::RobustnessResult> robust;
  if (!o.robustness.skip) {
    robust = RunRobustnessThrough(rt, dds, model, steps, o, result);
    if (!robust) return 130;
  }
  DeliverEverything(dds);
  services::DeploymentSummary summary = services::Summarise(dds, result);
  if (o.compare) services::CompareWithInProcess(model, steps, o.settings, dds, result, &summary);
  nlohmann::json json = experiment::ReportJson(result, o.settings);
  json["deployment"] = experiment::DeploymentJson(summary);
  if (!real_time.rows.empty())
    json["deployment"]["real_time"] = experiment::RealTimeJson(real_time);
  std::string md = experiment::ReportMarkdown(result, o.settings) +
                   experiment::DeploymentMarkdown(summary) +
                   experiment::RealTimeMarkdown(real_time);
  if (robust) {
    json["robustness"] = experiment::RobustnessJson(*robust, o.robustness.settings);
    md += experiment::RobustnessMarkdown(*robust, o.robustness.settings);
  }
  if (Result<void> ok = Write(o.out_dir, "report.json", json.dump(2) + "\n"); !ok)
    return std::unexpected(ok.error());
  if (Result<void> ok = Write(o.out_dir, "report.md", md); !ok) return std::unexpected(ok.error());
  std::printf("%s", md.c_str());
  std::printf("wrote %s/report.json, %s/report.md\n", o.out_dir.c_str(), o.out_dir.c_str());
  return summary.decisions_compared > 0 && summary.decisions_equal != summary.decisions_compared
             ? 1
             : 0;
}

}  // namespace
}  // namespace triprtd

int main(int argc, char** argv) {
  using namespace triprtd;
  CLI::App app{
      "TRIP-RTD simulator: runs the paper's experiment through the DDS deployment (deterministic "
      "mode: "
      "simulated time is frozen while the deployment plans)"};
  DriverOptions o;
  AddDriverOptions(app, &o);
  if (std::optional<int> rc = services::ParseArguments(app, argc, argv, "simulator")) return *rc;
  o.await_healthy_given = app.count("--await-healthy") > 0;
  if (Result<void> ok = experiment::ParseHeldOut(&o.robustness); !ok)
    return services::Refuse("simulator", ok.error().message + " (see --help)");
  o.settings.subintervals = o.link.workers;
  o.link.plan_timeout = std::chrono::milliseconds(o.plan_timeout_ms);
  o.link.tick_timeout = std::chrono::milliseconds(o.tick_timeout_ms);
  o.link.discovery_timeout = std::chrono::seconds(o.discovery_s);

  Result<services::Bundle> bundle = services::LoadBundle(o.service);
  if (!bundle) return services::Refuse("simulator", bundle.error().message);
  if (Result<void> ok = experiment::ChooseSafety(bundle->config, bundle->planning->fits(),
                                                 bundle->gaits, o.safety, &o.settings);
      !ok) {
    return services::Refuse("simulator", ok.error().message);
  }
  o.settings.trial = bundle->config.stumble_run;
  o.settings.trial.friction_utilisation = 1.0;  // trials are judged at the full μ, as in process
  o.link.trial = o.settings.trial;
  Result<services::ServiceRuntime> rt = services::StartService(o.service, "simulator");
  if (!rt) return services::Refuse("simulator", rt.error().message);
  const biped::BipedModel& model = bundle->planning->model();
  auto dds = services::DdsExperimentLink::Create(*rt->participant, model, o.link);
  if (!dds) return services::Refuse("simulator", dds.error().message);
  if (Result<void> ok = AwaitDeployment(*rt, **dds, o); !ok)
    return services::Refuse("simulator", ok.error().message);

  const std::vector<experiment::StepLengthInputs> steps = StepsOf(*bundle);
  std::printf(
      "simulator: %zu step lengths x %d K_h through the deployment, %d sampled + %d audit k_h, "
      "oracle over %d k_p\n",
      steps.size(), o.settings.subintervals, o.settings.sampled_k_h, o.settings.audit_k_h,
      o.settings.oracle_grid);
  std::fflush(stdout);
  const services::RealTimeStudy real_time = services::RunRealTimeStudy(
      **dds, model, steps, o.settings, o.latencies,
      [start = std::chrono::steady_clock::now()](const services::RealTimeRow& r, int stumbles) {
        std::printf("simulator: real time, +%d ms: %d / %d recovered (%.1f s)\n",
                    r.added_latency_ms, r.recovered, stumbles, SecondsSince(start));
        std::fflush(stdout);
      });
  if (o.real_time_only) {
    DeliverEverything(**dds);
    const std::string md = experiment::RealTimeMarkdown(real_time);
    if (Result<void> ok = Write(o.out_dir, "realtime.md", md); !ok)
      return services::Refuse("simulator", ok.error().message);
    if (Result<void> ok =
            Write(o.out_dir, "realtime.json", experiment::RealTimeJson(real_time).dump(2) + "\n");
        !ok) {
      return services::Refuse("simulator", ok.error().message);
    }
    std::printf("%s", md.c_str());
    return 0;
  }
  Result<int> rc = RunDeterministic(*rt, **dds, model, steps, o, real_time);
  if (!rc) return services::Refuse("simulator", rc.error().message);
  return *rc;
}
