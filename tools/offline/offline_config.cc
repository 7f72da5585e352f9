#include "offline_config.h"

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
    root->RejectUnknownKeys({"model", "gaits"});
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
    return c;
  });
}

}  // namespace triprtd::offline
