/// triprtd_experiment: the paper's experiment (DESIGN.md §7) on the artifact bundle. Today:
/// `--in-process` (the planner subproblems solved in sequence in this process). Exit status:
/// 0 done, 1 could not run, 2 bad input (a missing or corrupted bundle file is named).

#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>

#include <CLI/CLI.hpp>

#ifndef TRIPRTD_PLOT_DIR
#define TRIPRTD_PLOT_DIR "tools/plot"
#endif

#include "protocol_options.h"
#include "report.h"
#include "report_plots.h"
#include "robustness_report.h"
#include "triprtd/biped/params.h"
#include "triprtd/bundle/manifest.h"
#include "triprtd/common/file_io.h"
#include "triprtd/config/biped_params.h"
#include "triprtd/config/offline_config.h"
#include "triprtd/experiment/experiment.h"
#include "triprtd/gait/gait_io.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set_io.h"

namespace triprtd {
namespace {

struct Options {
  std::string config_file = "deploy/config/offline.yaml", bundle_dir = "out/bundle",
              out_dir = "out/report";
  std::string scenario, plot_dir = TRIPRTD_PLOT_DIR;
  bool in_process = false, no_ipopt = false, no_plots = false;
  std::string safety = "auto";
  experiment::ExperimentSettings settings;
  experiment::RobustnessOptions robustness;
};

void AddOptions(CLI::App& app, Options* o) {
  app.add_flag("--in-process", o->in_process,
               "Solve the planner subproblems in this process (no DDS)")
      ->required();
  app.add_option("--config", o->config_file,
                 "Offline pipeline config (YAML): the toe-catch settings")
      ->capture_default_str();
  app.add_option("--bundle", o->bundle_dir, "Artifact bundle directory")->capture_default_str();
  app.add_option("--out", o->out_dir, "Folder for report.json and report.md")
      ->capture_default_str();
  experiment::AddProtocolOptions(app, &o->settings, "0: none");
  experiment::AddSafetyOption(app, &o->safety);
  experiment::AddRobustnessOptions(app, &o->robustness);
  app.add_option("--deadline", o->settings.ipopt_settings.deadline,
                 "Ipopt deadline per subproblem [s]")
      ->capture_default_str();
  app.add_flag("--no-ipopt", o->no_ipopt, "Skip the Ipopt comparison");
  app.add_flag("--no-plots", o->no_plots, "Skip Fig. 2b and Fig. 3");
  app.add_option("--plot-dir", o->plot_dir, "Folder of the gnuplot scripts")->capture_default_str();
  app.add_option("--scenario", o->scenario,
                 "The stumbles scenario the bundle was built on, if not the config's (see "
                 "triprtd_offline --scenario)");
}

// What the experiment runs on: the config (with the chosen scenario), the model and the
// bundle's gaits, fits and target sets (each checked against the manifest), per step length.
struct Inputs {
  config::OfflineConfig config;
  std::unique_ptr<biped::BipedModel> model;
  std::vector<gait::Gait> gaits;
  std::vector<stumble::StepLengthFit> fits;
  std::vector<targetset::TargetSet> targets;
  std::vector<experiment::StepLengthInputs> steps;  // point into the above
};

Result<std::unique_ptr<Inputs>> LoadInputs(const Options& o) {
  auto in = std::make_unique<Inputs>();
  Result<config::OfflineConfig> c = config::LoadOfflineConfig(o.config_file);
  if (!c) return std::unexpected(c.error());
  if (!o.scenario.empty()) {
    c = config::WithScenario(*c, o.scenario);
    if (!c) return Fail("--scenario: " + c.error().message);
  }
  in->config = std::move(*c);
  Result<bundle::Manifest> manifest = bundle::ReadManifest(o.bundle_dir);
  if (!manifest)
    return Fail(manifest.error().message + " (run tools/main_job.sh or the offline stages first)");
  for (const auto& [name, version] :
       {std::pair{gait::kGaitFileName, gait::kGaitFileFormatVersion},
        std::pair{stumble::kFitFileName, stumble::kFitFileFormatVersion},
        std::pair{targetset::kTargetSetFileName, targetset::kTargetSetFileFormatVersion}}) {
    if (Result<void> ok = bundle::VerifyFile(o.bundle_dir, *manifest, name, version); !ok)
      return std::unexpected(ok.error());
  }
  const std::filesystem::path dir(o.bundle_dir);
  Result<std::vector<gait::Gait>> gaits = gait::LoadGaitLibrary(dir / gait::kGaitFileName);
  if (!gaits) return std::unexpected(gaits.error());
  Result<std::vector<stumble::StepLengthFit>> fits = stumble::LoadFits(dir / stumble::kFitFileName);
  if (!fits) return std::unexpected(fits.error());
  Result<std::vector<targetset::TargetSet>> targets =
      targetset::LoadTargetSets(dir / targetset::kTargetSetFileName);
  if (!targets) return std::unexpected(targets.error());
  if (fits->size() != targets->size()) {
    return Fail(o.bundle_dir + ": " + std::to_string(fits->size()) + " step lengths but " +
                std::to_string(targets->size()) + " target sets");
  }
  Result<biped::BipedParams> params =
      config::LoadBipedParams(in->config.params_file, in->config.parameter_set);
  if (!params) return std::unexpected(params.error());
  in->model = std::make_unique<biped::BipedModel>(*params);
  in->gaits = std::move(*gaits);
  in->fits = std::move(*fits);
  in->targets = std::move(*targets);
  for (std::size_t s = 0; s < in->fits.size(); ++s) {
    const int g = in->fits[s].gait_index;
    if (g < 0 || g >= static_cast<int>(in->gaits.size())) {
      return Fail("fits.json step " + std::to_string(s) + " names gait " + std::to_string(g) +
                  ", not in gaits.json");
    }
    const double length = in->fits[s].step_length;
    in->steps.push_back({&in->gaits[g], &in->fits[s], &in->targets[s],
                         config::ToeCatchFor(in->config, length),
                         config::KneeTrackingFor(in->config, length)});
  }
  return in;
}

// Prints "  done/total WHAT done (elapsed)" every 10 and at the end.
std::function<void(int, int)> Progress(std::string what) {
  return [what = std::move(what), start = std::chrono::steady_clock::now()](int done, int total) {
    if (done % 10 == 0 || done == total) {
      std::printf("  %d/%d %s done (%.1f s)\n", done, total, what.c_str(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      std::fflush(stdout);
    }
  };
}

int Refuse(const std::string& message, int code) {
  std::fprintf(stderr, "triprtd_experiment: %s\n", message.c_str());
  return code;
}

// Runs the protocol (and the robustness study unless skipped) on the loaded inputs, writes
// report.json, report.md and the plots; the exit code.
int RunAndReport(const Options& o, const Inputs& in) {
  const experiment::ExperimentSettings& settings = o.settings;
  std::printf(
      "experiment: %zu step lengths x %d K_h, %d K_p subproblems each (exact%s), %d sampled + %d "
      "audit k_h, oracle over %d k_p\n",
      in.steps.size(), settings.subintervals, settings.subintervals,
      settings.ipopt ? " and Ipopt" : "", settings.sampled_k_h, settings.audit_k_h,
      settings.oracle_grid);
  const experiment::ExperimentResult result =
      experiment::RunExperiment(*in.model, in.steps, settings, Progress("K_h"));
  std::optional<experiment::RobustnessResult> robust;
  if (!o.robustness.skip) {
    const experiment::RobustnessSettings& rs = o.robustness.settings;
    std::printf(
        "robustness: %d perturbed onsets per step length, %zu held-out humans, adversarial "
        "audit over %d + %d k_h and %d onsets per feasible K_h\n",
        rs.onsets_per_step, rs.held_out.size(), rs.adversarial_grid, rs.adversarial_refine,
        rs.adversarial_onsets);
    robust = experiment::RunRobustness(*in.model, in.steps, settings, rs, result,
                                       Progress("robustness units"));
  }
  std::filesystem::create_directories(o.out_dir);
  const std::filesystem::path json = std::filesystem::path(o.out_dir) / "report.json";
  const std::filesystem::path md = std::filesystem::path(o.out_dir) / "report.md";
  nlohmann::json report_json = experiment::ReportJson(result, settings);
  std::string report = experiment::ReportMarkdown(result, settings);
  if (robust) {
    report_json["robustness"] = experiment::RobustnessJson(*robust, o.robustness.settings);
    report += experiment::RobustnessMarkdown(*robust, o.robustness.settings);
  }
  if (Result<void> ok = WriteFileAtomically(json, report_json.dump(1) + "\n"); !ok)
    return Refuse(ok.error().message, 1);
  if (Result<void> ok = WriteFileAtomically(md, report); !ok) return Refuse(ok.error().message, 1);
  if (!o.no_plots) {
    experiment::MakeReportPlots(*in.model, in.steps, result, settings, o.out_dir, o.plot_dir);
    if (robust) {
      experiment::MakeRobustnessPlot(*in.model, in.steps, result, *robust, settings, o.out_dir,
                                     o.plot_dir);
    }
  }
  std::printf(
      "%s\nwrote %s, %s%s\n", report.c_str(), json.c_str(), md.c_str(),
      o.no_plots ? ""
                 : (", plots in " + (std::filesystem::path(o.out_dir) / "plots").string()).c_str());
  return 0;
}

}  // namespace
}  // namespace triprtd

int main(int argc, char** argv) {
  using namespace triprtd;
  CLI::App app{"TRIP-RTD experiment: plan and simulate the paper's stumble trials on the bundle."};
  Options o;
  AddOptions(app, &o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);
    return Refuse(std::string(error.what()) + " (see --help)", 2);
  }
  o.settings.ipopt = !o.no_ipopt;
  if (Result<void> ok = experiment::ParseHeldOut(&o.robustness); !ok)
    return Refuse(ok.error().message + " (see --help)", 2);
  try {
    Result<std::unique_ptr<Inputs>> in = LoadInputs(o);
    if (!in) return Refuse(in.error().message, 2);
    // Trials are judged at the full μ, under the scenario's contact physics.
    o.settings.trial.strict_contact = (*in)->config.stumble_run.strict_contact;
    if (Result<void> ok = experiment::ChooseSafety((*in)->config, (*in)->fits, (*in)->gaits,
                                                   o.safety, &o.settings);
        !ok) {
      return Refuse(ok.error().message, 2);
    }
    return RunAndReport(o, **in);
  } catch (const std::exception& error) {
    return Refuse(error.what(), 1);
  }
}
