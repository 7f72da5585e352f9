#pragma once
/// The experiment protocol's flags, the same for triprtd_experiment and the DDS driver.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "triprtd/config/offline_config.h"
#include "triprtd/experiment/experiment.h"
#include "triprtd/experiment/robustness.h"

namespace triprtd::experiment {

/// --sampled, --audit, --oracle-grid and --seed into `s`; `oracle_note` is added to the
/// oracle's help ("0: none" and where it simulates).
inline void AddProtocolOptions(CLI::App& app, ExperimentSettings* s,
                               const std::string& oracle_note) {
  app.add_option("--sampled", s->sampled_k_h, "Sampled k_h per feasible K_h")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--audit", s->audit_k_h, "Audit k_h per feasible K_h (ends included)")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000));
  app.add_option("--oracle-grid", s->oracle_grid,
                 "k_p values of the oracle per K_h (" + oracle_note + ")")
      ->capture_default_str();
  app.add_option("--seed", s->seed, "Seed of the sampled k_h")->capture_default_str();
}

/// --safety: which constraints over the whole step the planner certifies (planner::
/// ParseSafetyRequest; resolved by ChooseSafety once the config is loaded).
inline void AddSafetyOption(CLI::App& app, std::string* choice) {
  app.add_option("--safety", *choice, planner::kSafetyRequestHelp)->capture_default_str();
}

/// The scenario's obstacle (one height per step length, or none) and the --safety choice
/// ("auto": every constraint the scenario has data for) into `settings`; fails naming --safety.
inline Result<void> ChooseSafety(const config::OfflineConfig& config,
                                 const std::vector<stumble::StepLengthFit>& fits,
                                 const std::vector<gait::Gait>& gaits, const std::string& choice,
                                 ExperimentSettings* settings) {
  settings->obstacles = config::TripObstacles(config, fits, gaits);
  Result<planner::SafetyRequest> request =
      planner::ParseSafetyRequest(choice, {true, true, !settings->obstacles.empty()});
  if (!request) return Fail("--safety: " + request.error().message);
  if (request->obstacle_clearance && settings->obstacles.empty()) {
    return Fail("--safety: obstacle asked, but the scenario's trip has no obstacle");
  }
  settings->safety = *request;
  return {};
}

/// The robustness study's flags (robustness.h); `held_out` collects --held-out texts, parsed
/// by ParseHeldOut after app.parse.
struct RobustnessOptions {
  bool skip = false;
  RobustnessSettings settings;
  std::vector<std::string> held_out;
};

inline void AddRobustnessOptions(CLI::App& app, RobustnessOptions* o) {
  app.add_flag("--no-robustness", o->skip,
               "Skip the robustness study (perturbed onsets, held-out humans, adversarial audit)");
  app.add_option("--perturbed-onsets", o->settings.onsets_per_step,
                 "Perturbed onsets per step length, each tried at every K_h (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  app.add_option("--onset-angle", o->settings.perturbation.angle,
                 "Perturbed start: each angle offset uniformly in +-this [rad]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.19));
  app.add_option("--onset-velocity", o->settings.perturbation.velocity,
                 "Perturbed start: each velocity scaled by 1 +- this [-]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.99));
  app.add_option("--onset-phase", o->settings.perturbation.phase,
                 "Perturbed onset: the catch's phase s moved by +-this [-]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.49));
  app.add_option("--onset-steps-before", o->settings.perturbation.steps_before,
                 "Perturbed start: nominal steps walked before the stumble step (even)")
      ->capture_default_str()
      ->check(CLI::Range(0, 20));
  app.add_option("--held-out", o->held_out,
                 "Held-out human variants, each key=value[,key=value] with keys gains (swing PD "
                 "scale), delay [s], noise [rad] (default: gains=0.8 gains=1.2 delay=0.02 "
                 "delay=0.04 noise=0.0262)");
  app.add_option("--held-out-k-h", o->settings.held_out_k_h,
                 "k_h per feasible K_h and held-out human (ends included)")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000));
  app.add_option("--adversarial-grid", o->settings.adversarial_grid,
                 "Adversarial audit: first grid of k_h per feasible K_h (0: no audit)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  app.add_option("--adversarial-refine", o->settings.adversarial_refine,
                 "Adversarial audit: k_h added around the worst")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  app.add_option("--adversarial-onsets", o->settings.adversarial_onsets,
                 "Adversarial audit: catch phases tried at the worst k_h (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  app.add_option("--robustness-seed", o->settings.seed, "Seed of the perturbations and draws")
      ->capture_default_str();
}

/// o->held_out into o->settings.held_out (the defaults if none given); the first bad one fails.
inline Result<void> ParseHeldOut(RobustnessOptions* o) {
  if (o->held_out.empty()) return {};
  o->settings.held_out.clear();
  for (const std::string& text : o->held_out) {
    Result<stumble::HumanVariant> v = stumble::ParseHumanVariant(text);
    if (!v) return Fail("--held-out: " + v.error().message);
    o->settings.held_out.push_back(*v);
  }
  return {};
}

}  // namespace triprtd::experiment
