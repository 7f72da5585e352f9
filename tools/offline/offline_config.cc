#include "offline_config.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "simulate_config.h"
#include "triprtd/common/config.h"

namespace triprtd::offline {

using simulate::ResolveConfigPath;

Result<OfflineConfig> LoadOfflineConfig(const std::filesystem::path& file) {
  Result<ConfigNode> root = ConfigNode::LoadFile(file);
  if (!root) return std::unexpected(root.error());
  return ParseConfig([&]() -> OfflineConfig {
    OfflineConfig c;
    c.file = file;
    std::ifstream in(file);
    std::ostringstream text;
    text << in.rdbuf();
    c.text = text.str();
    root->RejectUnknownKeys({"model", "gaits", "stumbles", "targetsets"});
    for (const std::string& key : root->Keys()) {
      c.section_text[key] = YAML::Dump(root->Child(key).yaml());
    }
    const ConfigNode model = root->Child("model");
    model.RejectUnknownKeys({"params_file", "parameter_set"});
    c.params_file = ResolveConfigPath(model.GetString("params_file"), file);
    c.parameter_set = model.GetString("parameter_set");

    const ConfigNode g = root->Child("gaits");
    g.RejectUnknownKeys({"seed_simulation", "step_lengths", "torque_limit", "friction_coefficient",
                         "friction_margin", "min_normal_force", "clearance", "min_phase_rate",
                         "max_zero_dynamics_multiplier", "grid_intervals", "ipopt", "controller",
                         "checks"});
    c.seed_simulation = ResolveConfigPath(g.GetString("seed_simulation"), file);
    const ConfigNode lengths = g.Child("step_lengths");
    lengths.RejectUnknownKeys({"min", "max", "count"});
    c.step_length_min = lengths.GetPositive("min");
    c.step_length_max = lengths.GetPositive("max");
    if (c.step_length_max < c.step_length_min) lengths.Throw("max", "must be >= min");
    c.step_length_count = lengths.GetInt("count");
    if (c.step_length_count < 1) lengths.Throw("count", "must be >= 1");

    gait::GaitDesign& d = c.design;
    d.torque_limit = g.GetPositive("torque_limit");
    d.friction_coefficient = g.GetPositive("friction_coefficient");
    d.friction_margin = g.GetDoubleIn("friction_margin", 1e-3, 1.0);
    d.min_normal_force = g.GetDoubleIn("min_normal_force", 0.0, 1e6);
    d.clearance = g.GetDoubleIn("clearance", 0.0, 0.5);
    d.min_phase_rate = g.GetPositive("min_phase_rate");
    d.max_zero_dynamics_multiplier = g.GetDoubleIn("max_zero_dynamics_multiplier", 1e-3, 0.999);
    d.grid_intervals = g.GetInt("grid_intervals");
    if (d.grid_intervals < 4 || d.grid_intervals > 400) g.Throw("grid_intervals", "must be in [4, 400]");
    const ConfigNode ipopt = g.Child("ipopt");
    ipopt.RejectUnknownKeys({"tol", "constr_viol_tol", "max_iter", "max_cpu_time"});
    d.ipopt_tol = ipopt.GetPositive("tol");
    d.ipopt_constr_viol_tol = ipopt.GetPositive("constr_viol_tol");
    d.ipopt_max_iter = ipopt.GetInt("max_iter");
    if (d.ipopt_max_iter < 1) ipopt.Throw("max_iter", "must be >= 1");
    d.ipopt_max_cpu_time = ipopt.GetPositive("max_cpu_time");

    const ConfigNode ctrl = g.Child("controller");
    ctrl.RejectUnknownKeys({"kp", "kd"});
    const std::vector<double> kp = ctrl.GetDoubles("kp", 4), kd = ctrl.GetDoubles("kd", 4);
    for (int i = 0; i < 4; ++i) {
      if (kp[i] < 0) ctrl.Throw("kp", "entries must be >= 0");
      if (kd[i] < 0) ctrl.Throw("kd", "entries must be >= 0");
      c.analysis.controller.kp[i] = kp[i];
      c.analysis.controller.kd[i] = kd[i];
    }
    c.analysis.controller.torque_limit = d.torque_limit;
    const ConfigNode checks = g.Child("checks");
    checks.RejectUnknownKeys({"perturbation", "perturbation_steps", "convergence_tolerance"});
    c.analysis.perturbation = checks.GetDoubleIn("perturbation", 0.0, 0.5);
    c.analysis.perturbation_steps = checks.GetInt("perturbation_steps");
    if (c.analysis.perturbation_steps < 1) checks.Throw("perturbation_steps", "must be >= 1");
    c.analysis.convergence_tolerance = checks.GetPositive("convergence_tolerance");
    c.toe_catch.nominal = c.analysis.controller;

    const ConfigNode st = root->Child("stumbles");
    st.RejectUnknownKeys({"onset_phase", "release_phase", "base_of_support_range",
                          "recovery_time_fraction", "knee_lift", "hold_torque_limit", "retraction_rate",
                          "swing_gains", "torso_gains", "knee_gains", "torque_limit",
                          "configurations", "knee_search", "steps_after",
                          "convergence_tolerance", "friction_utilisation"});
    stumble::ToeCatchConfig& t = c.toe_catch;
    t.onset_phase = st.GetDoubleIn("onset_phase", 0.01, 0.98);
    t.release_phase = st.GetDoubleIn("release_phase", 0.02, 0.99);
    t.base_of_support_range = st.GetDoubleIn("base_of_support_range", 0.0, 0.49);
    t.recovery_time_fraction = st.GetDoubleIn("recovery_time_fraction", 0.01, 2.0);
    t.knee_lift = st.GetDoubleIn("knee_lift", 0.0, 1.49);
    const ConfigNode hold = st.Child("hold_torque_limit");
    hold.RejectUnknownKeys({"shortest", "longest"});
    c.hold_torque_limit_shortest = hold.GetPositive("shortest");
    c.hold_torque_limit_longest = hold.GetPositive("longest");
    const ConfigNode retraction = st.Child("retraction_rate");
    retraction.RejectUnknownKeys({"shortest", "longest"});
    c.retraction_rate_shortest = retraction.GetDoubleIn("shortest", 0.0, 20.0);
    c.retraction_rate_longest = retraction.GetDoubleIn("longest", 0.0, 20.0);
    const std::vector<double> swing = st.GetDoubles("swing_gains", 2);
    const std::vector<double> torso = st.GetDoubles("torso_gains", 2);
    const std::vector<double> knee = st.GetDoubles("knee_gains", 2);
    t.swing_kp = swing[0]; t.swing_kd = swing[1];
    t.torso_kp = torso[0]; t.torso_kd = torso[1];
    t.knee_kp = knee[0]; t.knee_kd = knee[1];
    t.torque_limit = st.GetPositive("torque_limit");
    t.Validate();
    c.knee_search.configurations = st.GetInt("configurations");
    const ConfigNode search = st.Child("knee_search");
    search.RejectUnknownKeys({"velocity_min", "velocity_max", "grid"});
    c.knee_search.velocity_min = search.GetDouble("velocity_min");
    c.knee_search.velocity_max = search.GetDouble("velocity_max");
    c.knee_search.grid = search.GetInt("grid");
    c.knee_search.Validate();
    c.stumble_run.steps_after = st.GetInt("steps_after");
    c.stumble_run.convergence_tolerance = st.GetPositive("convergence_tolerance");
    c.stumble_run.friction_utilisation = st.GetDoubleIn("friction_utilisation", 1e-3, 1.0);

    const ConfigNode ts = root->Child("targetsets");
    ts.RejectUnknownKeys({"grid", "steps_after", "convergence_tolerance", "shrink_margin", "check_stumble_step",
                         "k_extension", "knee_tick"});
    c.target_sets.grid = ts.GetInt("grid");
    c.target_sets.steps_after = ts.GetInt("steps_after");
    c.target_sets.convergence_tolerance = ts.GetPositive("convergence_tolerance");
    c.target_sets.shrink_margin = ts.GetDoubleIn("shrink_margin", 0.0, 1.0);
    c.target_sets.check_stumble_step = ts.GetBoolOr("check_stumble_step", true);
    c.target_sets.k_extension = ts.Has("k_extension") ? ts.GetDoubleIn("k_extension", 0.0, 0.5) : 0.0;
    c.knee_tick = ts.Has("knee_tick") ? ts.GetDoubleIn("knee_tick", 0.0, 0.1) : 1e-3;
    c.target_sets.stumble_run.steps_after = c.stumble_run.steps_after;
    c.target_sets.stumble_run.convergence_tolerance = c.stumble_run.convergence_tolerance;
    c.target_sets.nominal = c.analysis.controller;
    c.target_sets.Validate();
    return c;
  });
}

stumble::ToeCatchConfig ToeCatchFor(const OfflineConfig& config, double step_length) {
  const double span = config.step_length_max - config.step_length_min;
  const double w = span > 0 ? std::clamp((step_length - config.step_length_min) / span, 0.0, 1.0) : 0.0;
  stumble::ToeCatchConfig t = config.toe_catch;
  t.hold_torque_limit = (1 - w) * config.hold_torque_limit_shortest + w * config.hold_torque_limit_longest;
  t.retraction_rate = (1 - w) * config.retraction_rate_shortest + w * config.retraction_rate_longest;
  return t;
}

tracking::KneeTrackingSettings KneeTrackingFor(const OfflineConfig& config, double step_length) {
  return tracking::KneeTrackingSettings::FromToeCatch(ToeCatchFor(config, step_length), config.knee_tick);
}

}  // namespace triprtd::offline
