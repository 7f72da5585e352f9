#pragma once
/// The experiment protocol's flags, the same for triprtd_experiment and the DDS driver.

#include <string>

#include <CLI/CLI.hpp>

#include "triprtd/experiment/experiment.h"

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

}  // namespace triprtd::experiment
