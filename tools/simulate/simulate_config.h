#pragma once
/// Configuration of the `triprtd_simulate` tool: model, initial state, controller and
/// simulator settings, read from one YAML file (deploy/config/simulate_demo.yaml documents
/// every key).

#include <filesystem>
#include <string>

#include "triprtd/biped/hybrid_simulator.h"
#include "triprtd/biped/joint_pd_controller.h"
#include "triprtd/biped/state.h"
#include "triprtd/common/result.h"

namespace triprtd::simulate {

/// How `initial_state.q` is written.
enum class QConvention {
  kTextbookDeg,  ///< (stance hip, swing hip, stance knee, swing knee, torso) [deg], book angles
  kTriprtdRad,   ///< our q order (q_h1, q_h2, q_h3, q_h4, q_p1) [rad]
};

/// Everything the tool needs to run one simulation.
struct SimulateConfig {
  /// Where the config came from (for messages).
  std::string source;
  /// Parameter file, already resolved against the working directory or the config's folder.
  std::filesystem::path params_file;
  std::string parameter_set = "rabbit";

  /// The given state, in our coordinates (q converted from the textbook convention if needed).
  biped::BipedState initial_state;
  QConvention convention = QConvention::kTextbookDeg;
  /// Treat `initial_state` as pre-impact and start from ApplyImpact's relabelled post state.
  bool apply_impact = true;

  biped::JointPdConfig controller;
  biped::SimulatorConfig simulation;
};

/// Loads and checks the config file. The error names the file, line and key.
Result<SimulateConfig> LoadSimulateConfig(const std::filesystem::path& file);

}  // namespace triprtd::simulate
