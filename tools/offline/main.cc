/// triprtd_offline: the offline pipeline that builds the artifact bundle, one stage per
/// subcommand. Stages: `gaits`, `stumbles`, `fits`, `targetsets`, `reach`; and the study
/// `severity` (the obstacle's severity grid, not a bundle stage). Exit status: 0 done, 1 could not
/// run, 2 bad config, 3 finished but some step length has no gait (named in the output and the
/// report).

#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "gait_stage.h"
#include "reach_stage.h"
#include "severity_study.h"
#include "stumble_stages.h"
#include "triprtd/common/log.h"
#include "triprtd/config/offline_config.h"

#ifndef TRIPRTD_PLOT_DIR
#define TRIPRTD_PLOT_DIR "tools/plot"
#endif

int main(int argc, char** argv) {
  CLI::App app{"TRIP-RTD offline pipeline: builds the artifact bundle stage by stage."};
  std::string config_file = "deploy/config/offline.yaml";
  triprtd::offline::StageOptions options;
  options.plot_dir = TRIPRTD_PLOT_DIR;
  app.add_option("--config", config_file, "Offline pipeline config (YAML)")->capture_default_str();
  app.add_option("--bundle", options.bundle_dir, "Artifact bundle directory")
      ->capture_default_str();
  app.add_option("--plot-dir", options.plot_dir, "Folder of the gnuplot scripts")
      ->capture_default_str();
  app.add_flag("--force", options.force, "Rebuild even if the bundle is up to date");
  app.add_flag(
      "--no-plots", [&options](std::int64_t) { options.plots = false; }, "Skip the plots");
  std::string scenario;
  app.add_option(
      "--scenario", scenario,
      "Build on this stumbles scenario instead of the config's (a key of stumbles.scenarios)");
  CLI::App* gaits = app.add_subcommand(
      "gaits", "Periodic gaits (Ipopt, HZD Bézier constraints), checked on the full hybrid model");
  CLI::App* stumbles = app.add_subcommand(
      "stumbles",
      "Toe-catch stumbles and the 100 recoveries (knee plans by search and interpolation)");
  CLI::App* fits = app.add_subcommand(
      "fits", "Eq. (9) trajectory fits of the recoveries, with held-out quality");
  CLI::App* targetsets = app.add_subcommand(
      "targetsets", "Target sets X_T: labelled (k_h, k_p) grid, CGAL hull, failures cut out");
  CLI::App* reach = app.add_subcommand(
      "reach",
      "Heel-strike joint reachable sets (polynomial zonotopes) per step length and subinterval");
  triprtd::offline::SeverityGrid severity_grid;
  CLI::App* severity = app.add_subcommand("severity",
                                          "The obstacle's severity grid: the library rebuilt per "
                                          "catch end and human strength (severity.md)");
  severity->add_option("--releases", severity_grid.release_phases, "Catch ends s [-]")
      ->capture_default_str();
  severity->add_option("--strengths", severity_grid.strengths, "Human strengths [N·m]")
      ->capture_default_str();
  severity
      ->add_option("--knee-grid", severity_grid.knee_grid,
                   "Knee-plan cells per axis (0: the config's)")
      ->capture_default_str();
  app.require_subcommand(1);
  for (CLI::App* sub : {gaits, stumbles, fits, targetsets, reach, severity})
    sub->fallthrough();  // options may follow
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);
    std::fprintf(stderr, "triprtd_offline: %s (see --help)\n", error.what());
    return 2;
  }
  try {
    triprtd::Result<triprtd::config::OfflineConfig> config =
        triprtd::config::LoadOfflineConfig(config_file);
    if (!config) {
      std::fprintf(stderr, "triprtd_offline: %s\n", config.error().message.c_str());
      return 2;
    }
    if (!scenario.empty()) {
      triprtd::Result<triprtd::config::OfflineConfig> chosen =
          triprtd::config::WithScenario(*config, scenario);
      if (!chosen) {
        std::fprintf(stderr, "triprtd_offline: --scenario: %s\n", chosen.error().message.c_str());
        return 2;
      }
      config = std::move(chosen);
    }
    if (gaits->parsed()) return triprtd::offline::RunGaitStage(*config, options);
    if (stumbles->parsed()) return triprtd::offline::RunStumbleStage(*config, options);
    if (fits->parsed()) return triprtd::offline::RunFitStage(*config, options);
    if (targetsets->parsed()) return triprtd::offline::RunTargetSetStage(*config, options);
    if (reach->parsed()) return triprtd::offline::RunReachStage(*config, options);
    if (severity->parsed())
      return triprtd::offline::RunSeverityStudy(*config, options, severity_grid);
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "triprtd_offline: %s\n", error.what());
    return 1;
  }
}
