#include "gait_stage.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "plot.h"
#include "simulate_config.h"
#include "stage_support.h"
#include "trajectory_writer.h"
#include "triprtd/biped/impact.h"
#include "triprtd/biped/params.h"
#include "triprtd/biped/phase.h"
#include "triprtd/bundle/manifest.h"
#include "triprtd/config/biped_params.h"
#include "triprtd/gait/gait_io.h"
#include "triprtd/gait/gait_library.h"

namespace triprtd::offline {
namespace {

// Everything that determines the gaits: the model and gaits sections of the offline config,
// the parameter file, the seed.
Result<std::string> ConfigHash(const OfflineConfig& config) {
  std::string all = config.section_text.at("model") + "\n--\n" + config.section_text.at("gaits") +
                    "\n--\n" + config.parameter_set + "\n--\n";
  for (const std::filesystem::path& file : {config.params_file, config.seed_simulation}) {
    std::ifstream in(file);
    if (!in) return Fail(file.string() + ": cannot read");
    std::ostringstream text;
    text << in.rdbuf();
    all += text.str() + "\n--\n";
  }
  return bundle::Sha256Hex(all);
}

bool UpToDate(const std::filesystem::path& dir, const std::string& hash) {
  Result<bundle::Manifest> m = bundle::ReadManifest(dir);
  if (!m || m->config_hash != hash) return false;
  return bundle::VerifyFile(dir, *m, gait::kGaitFileName, gait::kGaitFileFormatVersion).has_value();
}

// Seed: the PD walk of the seed simulation config, its last step fitted.
Result<gait::GaitGuess> Seed(const biped::BipedModel& model, const OfflineConfig& config,
                             double* seed_length) {
  Result<simulate::SimulateConfig> sim = simulate::LoadSimulateConfig(config.seed_simulation);
  if (!sim) return std::unexpected(sim.error());
  biped::BipedState x0 = sim->initial_state;
  if (sim->apply_impact) x0 = biped::ApplyImpact(model, x0).post;
  biped::JointPdController controller(sim->controller);
  biped::SimulatorConfig sc = sim->simulation;
  sc.sample_interval = 0.002;
  const biped::SimulationResult walk = biped::Simulate(model, x0, &controller, sc);
  const int completed = static_cast<int>(walk.steps.size()) - (walk.fell() ? 1 : 0);
  if (completed < 2) {
    return Fail(config.seed_simulation.string() + ": the seed walk completed only " +
                std::to_string(completed) + " step(s); it must walk to seed the gait solve");
  }
  *seed_length = walk.steps[completed - 1].step_length;
  return gait::GuessFromSimulatedStep(walk, completed - 1);
}

// Report table (Markdown) of the stage.
std::string GaitReport(const std::vector<gait::GaitEntry>& entries, double wall_time) {
  std::ostringstream out;
  out << "# Gait library\n\n"
      << "| step length [m] | ok | Ipopt status | iterations | solve [s] | max violation | "
         "spectral radius | one step from the gait: ‖P(x)−x‖ | step time [s] | max abs(u) [N·m] | "
         "min Fn [N] | "
         "±5 % perturbation after 50 steps |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  char line[512];
  for (const gait::GaitEntry& e : entries) {
    if (!e.report.converged) {
      std::snprintf(line, sizeof line, "| %.4f | NO | no gait (see below) | | | | | | | | | |\n",
                    e.step_length);
      out << line;
      continue;
    }
    std::snprintf(
        line, sizeof line,
        "| %.4f | %s | %s | %d | %.2f | %.1e | %.3f | %.1e | %.3f | %.1f | %.0f | %.1e / %.1e |\n",
        e.step_length, e.ok ? "yes" : "NO", e.report.status.c_str(), e.report.iterations,
        e.report.wall_time, e.report.max_constraint_violation, e.analysis.spectral_radius,
        e.analysis.gait_step_residual, e.gait.step_time, e.analysis.max_abs_torque,
        e.analysis.min_normal_force, e.analysis.perturbed_distance_plus,
        e.analysis.perturbed_distance_minus);
    out << line;
  }
  for (const gait::GaitEntry& e : entries) {
    if (!e.ok) out << "\n- " << e.error;
  }
  out << "\n\nTotal wall time " << wall_time << " s.\n";
  return out.str();
}

// Per gait: the fixed-point step simulated and drawn (stick figure, joint angles and torques
// against t) and the virtual constraints and feedforward against θ.
void Plot(const biped::BipedModel& model, const gait::GaitEntry& e, const OfflineConfig& config,
          const std::filesystem::path& dir, const StageOptions& options) {
  std::filesystem::create_directories(dir);
  gait::AnalysisSettings settings = config.analysis;
  settings.simulator.sample_interval = 0.002;
  Result<biped::SimulationResult> step =
      gait::SimulatePeriod(model, e.gait, e.analysis.fixed_point, 1, settings);
  if (step) {
    if (Result<void> wrote = simulate::WriteTrajectoryCsv(dir / "trajectory.csv", model, *step);
        !wrote) {
      std::printf("    warning: %s\n", wrote.error().message.c_str());
    }
    simulate::PlotOptions plot;
    plot.plot_dir = options.plot_dir;
    plot.strobe_interval = 0.05;
    const simulate::PlotReport report = simulate::MakePlots(model, *step, dir, plot);
    for (const simulate::PlotFailure& f : report.failures) {
      std::printf("    warning: %s not drawn: %s\n", f.file.c_str(), f.message.c_str());
    }
  }
  std::ofstream csv(dir / "profile.csv");
  csv << "theta,s,q_h1,q_h2,q_h3,q_h4,q_p1,u_stance_hip,u_swing_hip,u_swing_knee,u_stance_knee\n";
  for (int i = 0; i <= 200; ++i) {
    const double s = i / 200.0;
    const double theta = e.gait.theta_plus + s * (e.gait.theta_minus - e.gait.theta_plus);
    const gait::GaitReference r = e.gait.ReferenceAt(theta);
    const biped::Torques u = e.gait.FeedforwardAt(s);
    csv << theta << "," << s;
    for (int k = 0; k < 5; ++k) csv << "," << r.q[k];
    for (int k = 0; k < 4; ++k) csv << "," << u[k];
    csv << "\n";
  }
  csv.close();
  if (!csv) std::printf("    warning: %s: cannot be written\n", (dir / "profile.csv").c_str());
  std::string plot_dir = options.plot_dir.string();
  if (!plot_dir.empty() && plot_dir.back() != '/') plot_dir += '/';
  char title[64];
  std::snprintf(title, sizeof title, "gait %.3f m", e.step_length);
  const std::string vars = "dir=" + simulate::GnuplotQuote(plot_dir) +
                           "; datafile=" + simulate::GnuplotQuote((dir / "profile.csv").string()) +
                           "; outfile=" + simulate::GnuplotQuote((dir / "profile.png").string()) +
                           "; plottitle=" + simulate::GnuplotQuote(title);
  if (Result<void> ran = simulate::RunGnuplotScript(
          "gnuplot", vars, options.plot_dir / "gait_profile.gp", dir / "gnuplot.log");
      !ran) {
    std::printf("    warning: profile.png not drawn: %s\n", ran.error().message.c_str());
  }
}

}  // namespace

int RunGaitStage(const OfflineConfig& config, const StageOptions& options) {
  Result<std::string> hash = ConfigHash(config);
  if (!hash) {
    std::fprintf(stderr, "triprtd_offline: %s\n", hash.error().message.c_str());
    return 1;
  }
  std::filesystem::create_directories(options.bundle_dir);
  if (!options.force && UpToDate(options.bundle_dir, *hash)) {
    std::printf("gaits: %s is up to date with %s (use --force to rebuild)\n",
                (options.bundle_dir / gait::kGaitFileName).c_str(), config.file.c_str());
    return 0;
  }
  Result<biped::BipedParams> params =
      config::LoadBipedParams(config.params_file, config.parameter_set);
  if (!params) {
    std::fprintf(stderr, "triprtd_offline: %s\n", params.error().message.c_str());
    return 2;
  }
  const biped::BipedModel model(*params);
  double seed_length = 0.0;
  Result<gait::GaitGuess> seed = Seed(model, config, &seed_length);
  if (!seed) {
    std::fprintf(stderr, "triprtd_offline: %s\n", seed.error().message.c_str());
    return 2;
  }
  const std::vector<double> lengths =
      gait::StepLengths(config.step_length_min, config.step_length_max, config.step_length_count);
  std::printf("gaits: %zu step lengths %.3f..%.3f m, seeded by a PD walk (%.3f m steps)\n",
              lengths.size(), config.step_length_min, config.step_length_max, seed_length);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<gait::GaitEntry> entries = gait::BuildGaitLibrary(
      model, config.design, lengths, *seed, seed_length, config.analysis,
      [&](int k, int n, const gait::GaitEntry& e) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (e.report.converged) {
          std::printf(
              "  [%2d/%d] %.4f m  %-16s %3d it %5.2f s  viol %.1e  rho %.3f  %s  (%.0f s)\n", k + 1,
              n, e.step_length, e.report.status.c_str(), e.report.iterations, e.report.wall_time,
              e.report.max_constraint_violation, e.analysis.spectral_radius,
              e.ok ? "ok" : e.error.c_str(), elapsed);
        } else {
          std::printf("  [%2d/%d] %.4f m  %s  (%.0f s)\n", k + 1, n, e.step_length, e.error.c_str(),
                      elapsed);
        }
        std::fflush(stdout);
      });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::filesystem::path gaits_file = options.bundle_dir / gait::kGaitFileName;
  if (Result<void> saved = gait::SaveGaitLibrary(gaits_file, config.parameter_set, entries);
      !saved) {
    std::fprintf(stderr, "triprtd_offline: %s\n", saved.error().message.c_str());
    return 1;
  }
  bundle::Manifest manifest;
  if (Result<bundle::Manifest> existing = bundle::ReadManifest(options.bundle_dir); existing) {
    manifest = *existing;
  }
  manifest.config_hash = *hash;
  if (Result<void> added = bundle::AddFile(options.bundle_dir, gait::kGaitFileName,
                                           gait::kGaitFileFormatVersion, &manifest);
      !added || !bundle::WriteManifest(options.bundle_dir, manifest)) {
    std::fprintf(stderr, "triprtd_offline: cannot update the bundle manifest\n");
    return 1;
  }
  const std::filesystem::path report = options.bundle_dir / "gaits.md";
  if (int rc = WriteReportFile(report, GaitReport(entries, wall))) return rc;
  int failed = 0;
  for (const gait::GaitEntry& e : entries) failed += e.ok ? 0 : 1;
  if (options.plots) {
    std::printf("gaits: drawing plots\n");
    for (std::size_t i = 0; i < entries.size(); ++i) {
      if (!entries[i].ok) continue;
      char name[32];
      std::snprintf(name, sizeof name, "gait_%02zu", i);
      Plot(model, entries[i], config, options.bundle_dir / "plots" / name, options);
    }
  }
  std::printf("gaits: %zu of %zu gaits pass every check, %.1f s in all; wrote %s, %s, %s\n",
              entries.size() - failed, entries.size(), wall, gaits_file.c_str(), report.c_str(),
              (options.bundle_dir / bundle::kManifestName).c_str());
  for (const gait::GaitEntry& e : entries) {
    if (!e.ok) std::printf("  no gait: %s\n", e.error.c_str());
  }
  return failed == 0 ? 0 : 3;
}

}  // namespace triprtd::offline
