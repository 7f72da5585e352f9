#include "severity_study.h"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "stage_support.h"
#include "triprtd/config/biped_params.h"
#include "triprtd/gait/gait_io.h"
#include "triprtd/stumble/recovery_library.h"

namespace triprtd::offline {

int RunSeverityStudy(const OfflineConfig& config, const StageOptions& options,
                     const SeverityGrid& grid) {
  if (config.toe_catch.catch_model != stumble::CatchModel::kObstacle) {
    std::fprintf(stderr, "triprtd_offline: severity: scenario '%s' has no obstacle\n",
                 config.scenario.c_str());
    return 2;
  }
  Result<std::vector<gait::Gait>> gaits =
      gait::LoadGaitLibrary(options.bundle_dir / gait::kGaitFileName);
  if (!gaits) {
    std::fprintf(stderr, "triprtd_offline: severity: %s\n", gaits.error().message.c_str());
    return 2;
  }
  Result<biped::BipedParams> params =
      config::LoadBipedParams(config.params_file, config.parameter_set);
  if (!params) {
    std::fprintf(stderr, "triprtd_offline: severity: %s\n", params.error().message.c_str());
    return 2;
  }
  const biped::BipedModel model(*params);
  stumble::KneeSearchSettings search = config.knee_search;
  if (grid.knee_grid > 0) search.grid = grid.knee_grid;
  const auto start = Clock::now();
  std::ostringstream md;
  md << "# Obstacle severity\n\nThe obstacle scenario's library rebuilt for each catch end and "
        "human strength (the rest of scenario `"
     << config.scenario << "` as it is; knee plans on a " << search.grid << "×" << search.grid
     << " grid). Each cell: library recoveries / nominal-knee recoveries of the "
     << gaits->size() * search.configurations
     << " stumbles; below, where the planned trials that did not recover failed.\n\n| catch | ";
  for (double f : grid.strengths) md << f << " N·m | ";
  md << "\n|---|";
  for (size_t i = 0; i < grid.strengths.size(); ++i) md << "---|";
  md << "\n";
  std::ostringstream phases;
  phases << "\n| catch | strength [N·m] | catch | swing_over | impact | later_steps "
            "|\n|---|---|---|---|---|---|\n";
  const int cells = static_cast<int>(grid.release_phases.size() * grid.strengths.size());
  int done = 0;
  for (double release : grid.release_phases) {
    md << "| 0.6–" << release << " | ";
    for (double strength : grid.strengths) {
      StumbleScenario scenario = config.selected;
      for (stumble::ToeCatchConfig* end : {&scenario.shortest, &scenario.longest}) {
        end->release_phase = release;
        end->hold_torque_limit = strength;
      }
      std::vector<stumble::StepLengthRecoveries> library(gaits->size());
      ParallelFor(static_cast<int>(gaits->size()), [&](int i) {
        const gait::Gait& g = (*gaits)[i];
        library[i] = stumble::BuildRecoveries(
            model, g, i, ToeCatchFor(config, scenario, g.step_length), config.stumble_run, search);
      });
      int recovered = 0, nominal = 0;
      std::map<std::string, int> failed;
      for (const stumble::StepLengthRecoveries& r : library) {
        for (const stumble::RecoveryTrial& t : r.trials) {
          recovered += t.outcome.recovered;
          nominal += t.nominal.recovered;
          ++failed[stumble::ToString(t.outcome.failure_phase)];
        }
      }
      md << recovered << " / " << nominal << " | ";
      phases << "| 0.6–" << release << " | " << strength << " | " << failed["catch"] << " | "
             << failed["swing_over"] << " | " << failed["impact"] << " | " << failed["later_steps"]
             << " |\n";
      std::printf("  severity %d/%d: catch to %.2f, %.0f N·m: %d recoveries, nominal %d (%.0f s)\n",
                  ++done, cells, release, strength, recovered, nominal, Since(start));
      std::fflush(stdout);
    }
    md << "\n";
  }
  md << phases.str() << "\nWall time " << Fixed(Since(start), 1) << " s.\n";
  const std::filesystem::path file = options.bundle_dir / "severity.md";
  if (int rc = WriteReportFile(file, md.str())) return rc;
  std::printf("severity: %d cells, %.1f s; wrote %s\n", cells, Since(start), file.c_str());
  return 0;
}

}  // namespace triprtd::offline
