/// triprtd_experiment: the paper's experiment (DESIGN.md §7) on the artifact bundle. Today:
/// `--in-process` (the planner subproblems solved in sequence in this process). Exit status:
/// 0 done, 1 could not run, 2 bad input (a missing or corrupted bundle file is named).

#include <cstdio>
#include <exception>
#include <fstream>

#include <CLI/CLI.hpp>

#ifndef TRIPRTD_PLOT_DIR
#define TRIPRTD_PLOT_DIR "tools/plot"
#endif

#include "offline_config.h"
#include "report_plots.h"
#include "triprtd/biped/params.h"
#include "triprtd/bundle/manifest.h"
#include "triprtd/common/file_io.h"
#include "triprtd/experiment/experiment.h"
#include "triprtd/gait/gait_io.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set_io.h"

int main(int argc, char** argv) {
  using namespace triprtd;
  CLI::App app{"TRIP-RTD experiment: plan and simulate the paper's stumble trials on the bundle."};
  std::string config_file = "deploy/config/offline.yaml", bundle_dir = "out/bundle", out_dir = "out/report";
  bool in_process = false;
  experiment::ExperimentSettings settings;
  app.add_flag("--in-process", in_process, "Solve the planner subproblems in this process (no DDS)")->required();
  app.add_option("--config", config_file, "Offline pipeline config (YAML): the toe-catch settings")->capture_default_str();
  app.add_option("--bundle", bundle_dir, "Artifact bundle directory")->capture_default_str();
  app.add_option("--out", out_dir, "Folder for report.json and report.md")->capture_default_str();
  app.add_option("--sampled", settings.sampled_k_h, "Sampled k_h per feasible K_h")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--audit", settings.audit_k_h, "Audit k_h per feasible K_h (ends included)")->capture_default_str()->check(CLI::Range(2, 1000));
  app.add_option("--oracle-grid", settings.oracle_grid, "k_p values of the oracle per K_h (0: none)")->capture_default_str();
  app.add_option("--deadline", settings.ipopt_settings.deadline, "Ipopt deadline per subproblem [s]")->capture_default_str();
  app.add_option("--seed", settings.seed, "Seed of the sampled k_h")->capture_default_str();
  bool no_ipopt = false, no_plots = false;
  std::string plot_dir = TRIPRTD_PLOT_DIR;
  app.add_flag("--no-ipopt", no_ipopt, "Skip the Ipopt comparison");
  app.add_flag("--no-plots", no_plots, "Skip Fig. 2b and Fig. 3");
  app.add_option("--plot-dir", plot_dir, "Folder of the gnuplot scripts")->capture_default_str();
  std::string scenario;
  app.add_option("--scenario", scenario,
                 "The stumbles scenario the bundle was built on, if not the config's (see triprtd_offline --scenario)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);
    std::fprintf(stderr, "triprtd_experiment: %s (see --help)\n", error.what());
    return 2;
  }
  settings.ipopt = !no_ipopt;
  try {
    Result<offline::OfflineConfig> config = offline::LoadOfflineConfig(config_file);
    if (!config) {
      std::fprintf(stderr, "triprtd_experiment: %s\n", config.error().message.c_str());
      return 2;
    }
    if (!scenario.empty()) {
      Result<offline::OfflineConfig> chosen = offline::WithScenario(*config, scenario);
      if (!chosen) {
        std::fprintf(stderr, "triprtd_experiment: --scenario: %s\n", chosen.error().message.c_str());
        return 2;
      }
      config = std::move(chosen);
    }
    // Trials are judged at the full μ, under the scenario's contact physics.
    settings.trial.strict_contact = config->stumble_run.strict_contact;
    Result<bundle::Manifest> manifest = bundle::ReadManifest(bundle_dir);
    if (!manifest) {
      std::fprintf(stderr, "triprtd_experiment: %s (run tools/main_job.sh or the offline stages first)\n",
                   manifest.error().message.c_str());
      return 2;
    }
    for (const auto& [name, version] : {std::pair{gait::kGaitFileName, gait::kGaitFileFormatVersion},
                                        std::pair{stumble::kFitFileName, stumble::kFitFileFormatVersion},
                                        std::pair{targetset::kTargetSetFileName, targetset::kTargetSetFileFormatVersion}}) {
      if (Result<void> ok = bundle::VerifyFile(bundle_dir, *manifest, name, version); !ok) {
        std::fprintf(stderr, "triprtd_experiment: %s\n", ok.error().message.c_str());
        return 2;
      }
    }
    Result<std::vector<gait::Gait>> gaits = gait::LoadGaitLibrary(std::filesystem::path(bundle_dir) / gait::kGaitFileName);
    Result<std::vector<stumble::StepLengthFit>> fits = stumble::LoadFits(std::filesystem::path(bundle_dir) / stumble::kFitFileName);
    Result<std::vector<targetset::TargetSet>> targets =
        targetset::LoadTargetSets(std::filesystem::path(bundle_dir) / targetset::kTargetSetFileName);
    for (const Error* e : {gaits ? nullptr : &gaits.error(), fits ? nullptr : &fits.error(), targets ? nullptr : &targets.error()}) {
      if (e) {
        std::fprintf(stderr, "triprtd_experiment: %s\n", e->message.c_str());
        return 2;
      }
    }
    if (fits->size() != targets->size()) {
      std::fprintf(stderr, "triprtd_experiment: %s: %zu step lengths but %zu target sets\n", bundle_dir.c_str(),
                   fits->size(), targets->size());
      return 2;
    }
    Result<biped::BipedParams> params = biped::LoadBipedParams(config->params_file, config->parameter_set);
    if (!params) {
      std::fprintf(stderr, "triprtd_experiment: %s\n", params.error().message.c_str());
      return 2;
    }
    const biped::BipedModel model(*params);
    std::vector<experiment::StepLengthInputs> steps;
    for (size_t s = 0; s < fits->size(); ++s) {
      const int g = (*fits)[s].gait_index;
      if (g < 0 || g >= static_cast<int>(gaits->size())) {
        std::fprintf(stderr, "triprtd_experiment: fits.json step %zu names gait %d, not in gaits.json\n", s, g);
        return 2;
      }
      steps.push_back({&(*gaits)[g], &(*fits)[s], &(*targets)[s], offline::ToeCatchFor(*config, (*fits)[s].step_length),
                       offline::KneeTrackingFor(*config, (*fits)[s].step_length)});
    }
    std::printf("experiment: %zu step lengths x %d K_h, %d K_p subproblems each (exact%s), %d sampled + %d audit k_h, oracle over %d k_p\n",
                steps.size(), settings.subintervals, settings.subintervals, settings.ipopt ? " and Ipopt" : "",
                settings.sampled_k_h, settings.audit_k_h, settings.oracle_grid);
    const experiment::ExperimentResult result = experiment::RunExperiment(
        model, steps, settings, [](int done, int total) {
          if (done % 10 == 0 || done == total) {
            std::printf("  %d/%d K_h done\n", done, total);
            std::fflush(stdout);
          }
        });
    std::filesystem::create_directories(out_dir);
    const std::filesystem::path json = std::filesystem::path(out_dir) / "report.json";
    const std::filesystem::path md = std::filesystem::path(out_dir) / "report.md";
    if (Result<void> ok = WriteFileAtomically(json, experiment::ReportJson(result, settings)); !ok) {
      std::fprintf(stderr, "triprtd_experiment: %s\n", ok.error().message.c_str());
      return 1;
    }
    const std::string report = experiment::ReportMarkdown(result, settings);
    if (Result<void> ok = WriteFileAtomically(md, report); !ok) {
      std::fprintf(stderr, "triprtd_experiment: %s\n", ok.error().message.c_str());
      return 1;
    }
    if (!no_plots) experiment::MakeReportPlots(model, steps, result, settings, out_dir, plot_dir);
    std::printf("%s\nwrote %s, %s%s\n", report.c_str(), json.c_str(), md.c_str(),
                no_plots ? "" : (", plots in " + (std::filesystem::path(out_dir) / "plots").string()).c_str());
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "triprtd_experiment: %s\n", error.what());
    return 1;
  }
}
