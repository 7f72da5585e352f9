/// triprtd_simulate: simulates the planar 5-link biped under the joint PD controller from a
/// YAML config, and writes trajectory.csv, steps.csv, summary.json and gnuplot pictures.
///
/// Exit status: 0 on a finished simulation (a fall is a result, not an error; a failed
/// picture is a warning), 2 on a bad command line or config, 1 on any other failure.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "plot.h"
#include "simulate_config.h"
#include "trajectory_writer.h"
#include "triprtd/biped/impact.h"
#include "triprtd/biped/joint_pd_controller.h"
#include "triprtd/biped/params.h"
#include "triprtd/biped/phase.h"
#include "triprtd/common/log.h"
#include "triprtd/config/biped_params.h"

#ifndef TRIPRTD_PLOT_DIR
#define TRIPRTD_PLOT_DIR "tools/plot"
#endif

namespace triprtd::simulate {
namespace {

constexpr int kExitFailure = 1;
constexpr int kExitBadConfig = 2;
constexpr const char* kProgram = "triprtd_simulate";

// Swing-foot height above which a "pre-impact" initial state is reported as off the ground.
constexpr double kPreImpactHeightWarning = 1e-3;  // [m]

struct Options {
  std::filesystem::path config_file = "deploy/config/simulate_demo.yaml";
  std::filesystem::path out_dir = "out/simulate";
  std::filesystem::path plot_dir = TRIPRTD_PLOT_DIR;
  std::optional<std::string> parameter_set;
  std::optional<int> max_steps;
  std::optional<double> max_time;
  double strobe_interval = 0.04;
  bool plots = true;
  std::string log_level = "info";
};

// CLI11's own PositiveNumber prints the whole double range in its message.
CLI::Validator PositiveNumber() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        std::size_t used = 0;
        double value = 0.0;
        try {
          value = std::stod(input, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != input.size() || !std::isfinite(value) || !(value > 0.0)) {
          return "expected a number > 0, got '" + input + "'";
        }
        return {};
      },
      "> 0", "POSITIVE");
}

int PrintError(const std::string& message, int code) {
  std::cerr << kProgram << ": " << message << '\n';
  return code;
}

// The state the simulation starts from: the configured one, or, when it is declared
// pre-impact, the relabelled post-impact state (so the first step starts consistently).
biped::BipedState StartState(const biped::BipedModel& model, const SimulateConfig& config) {
  const biped::BipedState& given = config.initial_state;
  if (!config.apply_impact) return given;
  const double height = biped::SwingFootHeight(model, given.q, given.prosthesis_in_stance);
  if (std::abs(height) > kPreImpactHeightWarning) {
    Log().warn("initial_state: declared pre-impact but the swing foot is {:.4f} m above ground",
               height);
  }
  const biped::ImpactResult impact = biped::ApplyImpact(model, given);
  Log().info("initial impact: impulse (t, n) = ({:.3f}, {:.3f}) N s, admissible: {}",
             impact.impulse.x(), impact.impulse.y(), impact.admissible());
  if (!impact.admissible()) {
    Log().warn(
        "initial_state: the impact of the given pre-impact state is not admissible "
        "(normal impulse > 0: {}, in friction cone: {}, old stance lifts off: {})",
        impact.normal_impulse_positive, impact.within_friction_cone, impact.old_stance_lifts_off);
  }
  return impact.post;
}

void PrintSummary(const SimulateConfig& config, const biped::SimulationResult& result,
                  const RunStats& stats) {
  std::printf("%s: parameter set '%s', %d step(s) completed, status %s\n", kProgram,
              config.parameter_set.c_str(), CompletedSteps(result), ToString(result.status));
  for (std::size_t i = 0; i < result.steps.size(); ++i) {
    const biped::StepRecord& step = result.steps[i];
    const bool aborted = result.fell() && i + 1 == result.steps.size();
    std::printf("  step %d  %-10s stance  t = %.3f .. %.3f s (%.3f s)", step.index,
                step.prosthesis_in_stance ? "prosthesis" : "intact", step.start_time, step.end_time,
                step.duration());
    if (aborted) {
      std::printf("  aborted by the fall\n");
    } else {
      std::printf("  length %.3f m  impulse n %.2f N s\n", step.step_length, step.impulse.y());
    }
  }
  if (result.fell()) {
    std::printf("  fall: %s at t = %.3f s: %s\n", ToString(result.fall_reason), result.final_time,
                result.fall_detail.c_str());
  }
  std::printf(
      "  simulated %.3f s in %.4f s wall (real-time factor %.1f), %ld rhs evaluations, "
      "distance %.3f m\n",
      stats.simulated_time, stats.wall_time, stats.real_time_factor(), result.rhs_evaluations,
      result.final_stance_foot_x);
}

// One line for all failed pictures; those failing for the same reason are listed together.
void PrintPlotFailures(const std::vector<PlotFailure>& failures) {
  if (failures.empty()) return;
  std::vector<std::pair<std::string, std::string>> by_message;  // (message, files)
  for (const PlotFailure& failure : failures) {
    auto same = std::find_if(by_message.begin(), by_message.end(),
                             [&](const auto& entry) { return entry.first == failure.message; });
    if (same == by_message.end()) {
      by_message.emplace_back(failure.message, failure.file);
    } else {
      same->second += ", " + failure.file;
    }
  }
  std::string line;
  for (const auto& [message, files] : by_message) {
    line += (line.empty() ? "" : "; ") + files + ": " + message;
  }
  std::printf("  warning: plots not drawn (CSV and JSON outputs are complete): %s\n", line.c_str());
}

int Run(const Options& options) {
  if (Result<void> level = SetLogLevel(options.log_level); !level) {
    return PrintError(level.error().message, kExitBadConfig);
  }
  Result<SimulateConfig> loaded = LoadSimulateConfig(options.config_file);
  if (!loaded) return PrintError(loaded.error().message, kExitBadConfig);
  SimulateConfig& config = *loaded;
  if (options.parameter_set) config.parameter_set = *options.parameter_set;
  if (options.max_steps) config.simulation.max_steps = *options.max_steps;
  if (options.max_time) config.simulation.max_time = *options.max_time;

  Result<biped::BipedParams> params =
      config::LoadBipedParams(config.params_file, config.parameter_set);
  if (!params) return PrintError(params.error().message, kExitBadConfig);
  const biped::BipedModel model(*params);
  biped::JointPdController controller(config.controller);
  const biped::BipedState x0 = StartState(model, config);

  constexpr double kStartTime = 0.0;  // [s]
  const auto start = std::chrono::steady_clock::now();
  const biped::SimulationResult result =
      biped::Simulate(model, x0, &controller, config.simulation, kStartTime);
  RunStats stats;
  stats.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats.simulated_time = result.final_time - kStartTime;

  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) {
    return PrintError(
        options.out_dir.string() + ": cannot create output folder (" + ec.message() + ")",
        kExitFailure);
  }
  std::vector<std::filesystem::path> written;
  const std::filesystem::path trajectory = options.out_dir / "trajectory.csv";
  const std::filesystem::path steps = options.out_dir / "steps.csv";
  const std::filesystem::path summary = options.out_dir / "summary.json";
  for (Result<void> ok :
       {WriteTrajectoryCsv(trajectory, model, result), WriteStepsCsv(steps, result),
        WriteSummaryJson(summary, config, result, stats)}) {
    if (!ok) return PrintError(ok.error().message, kExitFailure);
  }
  written.insert(written.end(), {trajectory, steps, summary});

  PrintSummary(config, result, stats);
  if (options.plots) {
    PlotOptions plot_options;
    plot_options.plot_dir = options.plot_dir;
    plot_options.strobe_interval = options.strobe_interval;
    const PlotReport report = MakePlots(model, result, options.out_dir, plot_options);
    written.insert(written.end(), report.written.begin(), report.written.end());
    PrintPlotFailures(report.failures);
  }
  std::printf("  wrote:");
  for (const std::filesystem::path& file : written) std::printf(" %s", file.c_str());
  std::printf("\n");
  return 0;
}

}  // namespace
}  // namespace triprtd::simulate

int main(int argc, char** argv) {
  using triprtd::simulate::kExitBadConfig;
  using triprtd::simulate::kExitFailure;
  triprtd::simulate::Options options;
  CLI::App app{
      "Simulates the planar 5-link human-prosthesis biped walking under a joint PD controller "
      "and writes trajectory.csv, steps.csv, summary.json and stick-figure pictures."};
  app.add_option("--config", options.config_file, "Simulation config (YAML)")
      ->capture_default_str();
  app.add_option("--out", options.out_dir, "Output folder (created if missing)")
      ->capture_default_str();
  app.add_option("--param-set", options.parameter_set,
                 "Parameter set name; overrides model.parameter_set");
  app.add_option("--steps", options.max_steps,
                 "Stop after N steps; overrides "
                 "simulation.max_steps")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()));
  app.add_option("--duration", options.max_time,
                 "Simulated time limit [s]; overrides simulation.max_time")
      ->check(triprtd::simulate::PositiveNumber());
  app.add_flag(
      "--no-plots", [&options](std::int64_t) { options.plots = false; },
      "Write only the CSV and JSON files, run no gnuplot");
  app.add_option("--plot-dir", options.plot_dir, "Folder of the gnuplot scripts (*.gp)")
      ->capture_default_str();
  app.add_option("--strobe-interval", options.strobe_interval,
                 "Time between stick-figure frames [s]")
      ->capture_default_str()
      ->check(triprtd::simulate::PositiveNumber());
  app.add_option("--log-level", options.log_level,
                 "trace, debug, info, warn, error, critical or off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help is reported as a "parse error" with exit code 0; real errors get one line.
    if (error.get_exit_code() == 0) return app.exit(error);
    std::cerr << triprtd::simulate::kProgram << ": " << error.what() << " (see --help)\n";
    return kExitBadConfig;
  }
  try {
    return triprtd::simulate::Run(options);
  } catch (const std::exception& error) {
    std::cerr << triprtd::simulate::kProgram << ": " << error.what() << '\n';
    return kExitFailure;
  }
}
