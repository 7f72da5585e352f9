#include "simulate_config.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>
#include <vector>

#include "triprtd/common/check.h"
#include "triprtd/config/config_node.h"

namespace triprtd::simulate {
namespace {

using config::ConfigNode;
using config::ParseConfig;
using config::ResolveConfigPath;

using biped::Vec4;
using biped::Vec5;

constexpr double kDegToRad = std::numbers::pi / 180.0;

template <int N>
Eigen::Matrix<double, N, 1> GetVector(const ConfigNode& node, std::string_view key) {
  const std::vector<double> values = node.GetDoubles(key, N);
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) out[i] = values[i];
  return out;
}

Vec4 GetNonNegativeVec4(const ConfigNode& node, std::string_view key) {
  const Vec4 values = GetVector<4>(node, key);
  for (int i = 0; i < 4; ++i) {
    if (values[i] < 0.0) {
      std::ostringstream message;
      message << "entry " << i << ": must be >= 0, got " << values[i];
      node.Throw(key, message.str());
    }
  }
  return values;
}

void ParseModel(const ConfigNode& node, const std::filesystem::path& file, SimulateConfig* out) {
  node.RejectUnknownKeys({"params_file", "parameter_set", "prosthesis_in_stance"});
  out->params_file = ResolveConfigPath(node.GetString("params_file"), file);
  out->parameter_set = node.GetStringOr("parameter_set", out->parameter_set);
  out->initial_state.prosthesis_in_stance = node.GetBoolOr("prosthesis_in_stance", true);
}

void ParseInitialState(const ConfigNode& node, SimulateConfig* out) {
  node.RejectUnknownKeys({"convention", "q", "qd", "apply_impact"});
  const std::string convention = node.GetStringOr("convention", "textbook_deg");
  const Vec5 q = GetVector<5>(node, "q");
  if (convention == "textbook_deg") {
    out->convention = QConvention::kTextbookDeg;
    out->initial_state.q = biped::FromTextbookConfiguration(q * kDegToRad);
  } else if (convention == "triprtd_rad") {
    out->convention = QConvention::kTriprtdRad;
    out->initial_state.q = q;
  } else {
    node.Throw("convention", "expected textbook_deg or triprtd_rad, got '" + convention + "'");
  }
  out->initial_state.qd = GetVector<5>(node, "qd");
  out->apply_impact = node.GetBoolOr("apply_impact", true);
}

void ParseController(const ConfigNode& node, biped::JointPdConfig* out) {
  node.RejectUnknownKeys({"kp", "kd", "reference_offset", "reference_slope", "torque_limit"});
  out->kp = GetNonNegativeVec4(node, "kp");
  out->kd = GetNonNegativeVec4(node, "kd");
  out->reference_offset = GetVector<4>(node, "reference_offset");
  out->reference_slope = GetVector<4>(node, "reference_slope");
  if (node.Has("torque_limit")) out->torque_limit = node.GetPositive("torque_limit");
}

void ParseSimulation(const ConfigNode& node, biped::SimulatorConfig* out) {
  node.RejectUnknownKeys({"max_steps", "max_time", "rel_tol", "abs_tol", "max_dt",
                          "guard_min_step_time", "sample_interval", "nominal_step_time"});
  out->max_steps = node.GetIntOr("max_steps", out->max_steps);
  if (out->max_steps < 1) node.Throw("max_steps", "must be >= 1");
  if (node.Has("max_time")) out->max_time = node.GetPositive("max_time");
  if (node.Has("rel_tol")) out->rel_tol = node.GetPositive("rel_tol");
  if (node.Has("abs_tol")) out->abs_tol = node.GetPositive("abs_tol");
  if (node.Has("max_dt")) out->max_dt = node.GetPositive("max_dt");
  // The simulator requires initial_dt <= max_dt; the first trial step is not worth a key.
  out->initial_dt = std::min(out->initial_dt, out->max_dt);
  if (node.Has("guard_min_step_time")) {
    out->guard_min_step_time = node.GetDoubleIn("guard_min_step_time", 0.0, 10.0);
  }
  // The tool's outputs are built from samples, so unlike the library it needs them.
  out->sample_interval = node.Has("sample_interval") ? node.GetPositive("sample_interval") : 0.005;
  if (node.Has("nominal_step_time")) {
    out->fall.nominal_step_time = node.GetPositive("nominal_step_time");
  }
  try {
    out->Validate();
  } catch (const ContractViolation& error) {
    node.Throw("", error.what());
  }
}

}  // namespace

Result<SimulateConfig> LoadSimulateConfig(const std::filesystem::path& file) {
  Result<ConfigNode> root = ConfigNode::LoadFile(file);
  if (!root) return std::unexpected(root.error());
  return ParseConfig([&]() -> SimulateConfig {
    root->RejectUnknownKeys({"model", "initial_state", "controller", "simulation"});
    SimulateConfig config;
    config.source = file.string();
    ParseModel(root->Child("model"), file, &config);
    ParseInitialState(root->Child("initial_state"), &config);
    ParseController(root->Child("controller"), &config.controller);
    if (std::optional<ConfigNode> simulation = root->OptionalChild("simulation")) {
      ParseSimulation(*simulation, &config.simulation);
    } else {
      config.simulation.sample_interval = 0.005;
    }
    return config;
  });
}

}  // namespace triprtd::simulate
