/// triprtd_scenarios: the catch scenarios side by side (the stumble issue's comparison): for
/// each scenario's bundle and in-process report, how far the caught toe moved during the
/// catch, the trunk pitch over the catch, how many library recoveries succeed, how often the
/// nominal knee recovers the same stumbles, the feasible K̄h and certified / oracle. Writes a
/// Markdown table. Exit status: 0 written, 2 bad input (the file is named).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "triprtd/biped/params.h"
#include "triprtd/config/biped_params.h"
#include "triprtd/config/offline_config.h"
#include "triprtd/stumble/stumble_io.h"

namespace {

using namespace triprtd;

struct Row {
  std::string name, catch_model, physics;
  double drift_median = 0, drift_max = 0;  // |Δx| of the caught toe during the catch [m]
  double pitch_median = 0;                 // trunk q_h1 at release − at onset [rad]
  int recovered = 0, nominal = 0, trials = 0;
  int feasible = 0, subintervals = 0;
  int experiment_trials = 0,
      nominal_trials_recovered = 0;  // the experiment's sampled trials, nominal knee
  double certified_over_oracle = 0;
  int oracle = 0;
  std::string no_experiment;  // why there is no experiment report (e.g. no target sets)
};

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Reads one "name=bundle_dir:report_dir" spec into a row; returns an error line or "".
std::string Measure(const config::OfflineConfig& config, const biped::BipedModel& model,
                    const std::string& spec, Row* row) {
  const size_t eq = spec.find('='), colon = spec.find(':', eq);
  if (eq == std::string::npos || colon == std::string::npos) {
    return "--scenario '" + spec + "': expected NAME=BUNDLE_DIR:REPORT_DIR";
  }
  row->name = spec.substr(0, eq);
  const auto it = config.scenarios.find(row->name);
  if (it == config.scenarios.end())
    return "--scenario: '" + row->name + "' is not one of the config's";
  row->catch_model = stumble::ToString(it->second.shortest.catch_model);
  row->physics = it->second.strict_contact ? "strict" : "bilateral stance, no impulse checks";
  const std::filesystem::path bundle = spec.substr(eq + 1, colon - eq - 1);
  const std::filesystem::path report = spec.substr(colon + 1);
  Result<std::vector<stumble::StepLengthRecoveries>> library =
      stumble::LoadRecoveries(bundle / stumble::kStumbleFileName);
  if (!library) return library.error().message;
  std::vector<double> drifts, pitches;
  for (const stumble::StepLengthRecoveries& length : *library) {
    for (const stumble::RecoveryTrial& trial : length.trials) {
      ++row->trials;
      row->recovered += trial.outcome.recovered;
      row->nominal += trial.nominal.recovered;
      const stumble::StumbleOutcome& o = trial.outcome;
      const double x0 = model.Position(biped::Point::kSwingFoot, o.onset_state.q, true).x();
      double drift = 0.0, pitch = 0.0;
      for (const biped::Sample& s : o.result.samples) {
        if (s.t < o.times.onset || s.t > o.times.release) continue;
        drift = std::max(drift,
                         std::abs(model.Position(biped::Point::kSwingFoot, s.x.q, true).x() - x0));
        pitch = s.x.q[biped::kTorso] - o.onset_state.q[biped::kTorso];
      }
      drifts.push_back(drift);
      pitches.push_back(pitch);
    }
  }
  row->drift_median = Median(drifts);
  row->drift_max = drifts.empty() ? std::nan("") : *std::max_element(drifts.begin(), drifts.end());
  row->pitch_median = Median(pitches);
  const std::filesystem::path json_file = report / "report.json";
  std::ifstream in(json_file);
  if (!in) {
    // A scenario whose chain stopped before the experiment (no target set) is a row too.
    row->no_experiment = "no experiment (" + json_file.string() + " absent)";
    return "";
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    row->feasible = j.at("feasible_k_h").get<int>();
    row->subintervals = j.at("k_h_subintervals").get<int>();
    row->oracle = j.at("oracle_feasible_k_h").get<int>();
    row->certified_over_oracle = j.at("certified_over_oracle").get<double>();
    row->experiment_trials = j.at("trials").get<int>();
    row->nominal_trials_recovered = j.at("nominal_successes").get<int>();
  } catch (const std::exception& e) {
    return json_file.string() + ": " + e.what();
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "TRIP-RTD catch scenarios side by side: catch drift, library recoveries, nominal "
      "success, feasible K̄h, certified / oracle."};
  std::string config_file = "deploy/config/offline.yaml", out_file = "out/report/scenarios.md";
  std::vector<std::string> specs;
  app.add_option("--config", config_file, "Offline pipeline config (YAML) with stumbles.scenarios")
      ->capture_default_str();
  app.add_option("--scenario", specs, "NAME=BUNDLE_DIR:REPORT_DIR, once per scenario")->required();
  app.add_option("--out", out_file, "Markdown file to write")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);
    std::fprintf(stderr, "triprtd_scenarios: %s (see --help)\n", error.what());
    return 2;
  }
  Result<config::OfflineConfig> config = config::LoadOfflineConfig(config_file);
  if (!config) {
    std::fprintf(stderr, "triprtd_scenarios: %s\n", config.error().message.c_str());
    return 2;
  }
  Result<biped::BipedParams> params =
      config::LoadBipedParams(config->params_file, config->parameter_set);
  if (!params) {
    std::fprintf(stderr, "triprtd_scenarios: %s\n", params.error().message.c_str());
    return 2;
  }
  const biped::BipedModel model(*params);
  std::vector<Row> rows(specs.size());
  for (size_t i = 0; i < specs.size(); ++i) {
    if (const std::string error = Measure(*config, model, specs[i], &rows[i]); !error.empty()) {
      std::fprintf(stderr, "triprtd_scenarios: %s\n", error.c_str());
      return 2;
    }
  }
  std::ofstream out(out_file);
  if (!out) {
    std::fprintf(stderr, "triprtd_scenarios: %s: cannot be written\n", out_file.c_str());
    return 2;
  }
  out << "## Catch scenarios on the same gaits\n\n"
      << "Each scenario's own library, fits, target sets, reachable sets and in-process "
         "experiment (deploy/config/offline.yaml, stumbles.scenarios; the bundle's is `"
      << config->scenario
      << "`). Catch drift: how far the caught toe moved in x from onset to "
         "release, over the library's trials; pitch: the trunk's q_h1 at release minus at onset "
         "(negative is forward).\n\n"
      << "| scenario | catch | contact physics | catch drift, median / max [mm] | trunk pitch over "
         "the catch, median [rad] | library recoveries | nominal knee on the library's stumbles | "
         "feasible K̄h | nominal knee on the experiment's trials | certified / oracle |\n"
      << "|---|---|---|---|---|---|---|---|---|---|\n";
  char line[512];
  for (const Row& r : rows) {
    std::snprintf(line, sizeof line,
                  "| %s | %s | %s | %.3g / %.3g | %+.3f | %d / %d | %d / %d (%.0f %%) | ",
                  r.name.c_str(), r.catch_model.c_str(), r.physics.c_str(), 1e3 * r.drift_median,
                  1e3 * r.drift_max, r.pitch_median, r.recovered, r.trials, r.nominal, r.trials,
                  r.trials ? 100.0 * r.nominal / r.trials : 0.0);
    out << line;
    if (!r.no_experiment.empty()) {
      out << r.no_experiment << " | — | — |\n";
      continue;
    }
    std::snprintf(
        line, sizeof line, "%d / %d | %d / %d (%.0f %%) | %d; %.2f |\n", r.feasible, r.subintervals,
        r.nominal_trials_recovered, r.experiment_trials,
        r.experiment_trials ? 100.0 * r.nominal_trials_recovered / r.experiment_trials : 0.0,
        r.oracle, r.certified_over_oracle);
    out << line;
  }
  out << "\nThe paper: 71 / 100 feasible K̄h, nominal knee 0 % (its simulator never checks ground "
         "forces). certified / oracle: oracle-feasible K̄h count; the fraction of them certified.\n";
  std::printf("triprtd_scenarios: wrote %s\n", out_file.c_str());
  return 0;
}
