#include "triprtd/config/offline_config.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "triprtd/common/check.h"
#include "triprtd/config/config_node.h"

namespace triprtd::config {

namespace {

// A scenario key that is one number, or {shortest, longest}: its values at the two ends.
std::pair<double, double> GetEnds(const ConfigNode& node, std::string_view key, double lo,
                                  double hi) {
  // Child() names a missing key; indexing the YAML node directly would throw YAML's own
  // InvalidNode out of the loader (found by tests/fuzz/config_fuzz.cc).
  if (const std::optional<ConfigNode> given = node.OptionalChild(key); given && given->IsMap()) {
    const ConfigNode& ends = *given;
    ends.RejectUnknownKeys({"shortest", "longest"});
    return {ends.GetDoubleIn("shortest", lo, hi), ends.GetDoubleIn("longest", lo, hi)};
  }
  const double v = node.GetDoubleIn(key, lo, hi);
  return {v, v};
}

// stumbles.scenarios.<name>: what differs between the ways of catching the toe.
StumbleScenario ParseScenario(const ConfigNode& node, const std::string& name,
                              const stumble::ToeCatchConfig& shared) {
  node.RejectUnknownKeys(
      {"catch", "release_phase", "base_of_support_range", "recovery_time_fraction", "knee_lift",
       "hold_torque_limit", "retraction_rate", "torso_gains", "knee_ramp_time",
       "friction_utilisation", "strict_contact", "obstacle", "fit_heel_strike_weight"});
  StumbleScenario sc;
  sc.name = name;
  stumble::ToeCatchConfig t = shared;
  const std::string catch_model = node.GetString("catch");
  if (catch_model == "obstacle") {
    t.catch_model = stumble::CatchModel::kObstacle;
  } else if (catch_model == "torque_hold") {
    t.catch_model = stumble::CatchModel::kTorqueHold;
  } else {
    node.Throw("catch", "must be obstacle or torque_hold, got '" + catch_model + "'");
  }
  t.release_phase = node.GetDoubleIn("release_phase", 0.02, 0.99);
  if (t.release_phase <= t.onset_phase) {
    node.Throw("release_phase", "must be after stumbles.onset_phase (" +
                                    std::to_string(t.onset_phase) + "), got " +
                                    std::to_string(t.release_phase));
  }
  t.knee_lift = node.GetDoubleIn("knee_lift", 0.0, 1.49);
  t.knee_ramp_time =
      node.Has("knee_ramp_time") ? node.GetDoubleIn("knee_ramp_time", 0.0, 0.49) : 0.0;
  sc.friction_utilisation = node.GetDoubleIn("friction_utilisation", 1e-3, 1.0);
  sc.strict_contact = node.GetBoolOr("strict_contact", true);
  sc.fits.heel_strike_weight = node.Has("fit_heel_strike_weight")
                                   ? node.GetDoubleIn("fit_heel_strike_weight", 0.0, 1e3)
                                   : 0.0;
  sc.shortest = sc.longest = t;
  auto ends = [&](const ConfigNode& from, std::string_view key, double lo, double hi,
                  double stumble::ToeCatchConfig::*field) {
    const auto [a, b] = GetEnds(from, key, lo, hi);
    sc.shortest.*field = a;
    sc.longest.*field = b;
  };
  ends(node, "base_of_support_range", 0.0, 0.49, &stumble::ToeCatchConfig::base_of_support_range);
  ends(node, "recovery_time_fraction", 0.01, 2.0, &stumble::ToeCatchConfig::recovery_time_fraction);
  ends(node, "hold_torque_limit", 1e-6, 1e4, &stumble::ToeCatchConfig::hold_torque_limit);
  ends(node, "retraction_rate", 0.0, 20.0, &stumble::ToeCatchConfig::retraction_rate);
  const ConfigNode torso = node.Child("torso_gains");
  ends(torso, "kp", 0.0, 1e5, &stumble::ToeCatchConfig::torso_kp);
  ends(torso, "kd", 0.0, 1e4, &stumble::ToeCatchConfig::torso_kd);
  torso.RejectUnknownKeys({"kp", "kd"});
  if (const std::optional<ConfigNode> face = node.OptionalChild("obstacle")) {
    face->RejectUnknownKeys({"height_above_toe", "lift_clearance", "lift_time_fraction"});
    const double height = face->GetDouble("height_above_toe");
    if (!(height > 0.0) || height >= 1.0) face->Throw("height_above_toe", "must be in (0, 1) m");
    sc.shortest.obstacle_height_above_toe = sc.longest.obstacle_height_above_toe = height;
    ends(*face, "lift_clearance", 0.0, 0.49, &stumble::ToeCatchConfig::lift_clearance);
    ends(*face, "lift_time_fraction", 1e-3, 1.0, &stumble::ToeCatchConfig::lift_time_fraction);
  } else if (t.catch_model == stumble::CatchModel::kObstacle) {
    node.Throw("obstacle", "is required with catch: obstacle");
  }
  sc.shortest.Validate();
  sc.longest.Validate();
  return sc;
}

void SelectScenario(const StumbleScenario& sc, OfflineConfig* c) {
  c->scenario = sc.name;
  c->selected = sc;
  c->toe_catch = sc.shortest;
  c->stumble_run.friction_utilisation = sc.friction_utilisation;
  c->stumble_run.strict_contact = sc.strict_contact;
  c->fits = sc.fits;
  c->target_sets.stumble_run.strict_contact = sc.strict_contact;
}

}  // namespace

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
      c.section_text[key] = root->Child(key).Dump();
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
    if (d.grid_intervals < 4 || d.grid_intervals > 400)
      g.Throw("grid_intervals", "must be in [4, 400]");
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
    st.RejectUnknownKeys({"scenario", "scenarios", "onset_phase", "swing_gains", "knee_gains",
                          "torque_limit", "configurations", "knee_search", "steps_after",
                          "convergence_tolerance"});
    // What every scenario shares.
    stumble::ToeCatchConfig shared;
    shared.nominal = c.analysis.controller;
    shared.onset_phase = st.GetDoubleIn("onset_phase", 0.01, 0.98);
    const std::vector<double> swing = st.GetDoubles("swing_gains", 2);
    const std::vector<double> knee = st.GetDoubles("knee_gains", 2);
    shared.swing_kp = swing[0];
    shared.swing_kd = swing[1];
    shared.knee_kp = knee[0];
    shared.knee_kd = knee[1];
    shared.torque_limit = st.GetPositive("torque_limit");
    const ConfigNode scenarios = st.Child("scenarios");
    for (const std::string& name : scenarios.Keys()) {
      c.scenarios[name] = ParseScenario(scenarios.Child(name), name, shared);
    }
    c.scenario = st.GetString("scenario");
    if (!c.scenarios.contains(c.scenario)) {
      std::string known;
      for (const auto& [name, unused] : c.scenarios) known += (known.empty() ? "" : ", ") + name;
      st.Throw("scenario", "'" + c.scenario + "' is not one of stumbles.scenarios (" + known + ")");
    }
    SelectScenario(c.scenarios.at(c.scenario), &c);
    c.knee_search.configurations = st.GetInt("configurations");
    const ConfigNode search = st.Child("knee_search");
    search.RejectUnknownKeys({"velocity_min", "velocity_max", "grid"});
    c.knee_search.velocity_min = search.GetDouble("velocity_min");
    c.knee_search.velocity_max = search.GetDouble("velocity_max");
    c.knee_search.grid = search.GetInt("grid");
    c.knee_search.Validate();
    c.stumble_run.steps_after = st.GetInt("steps_after");
    c.stumble_run.convergence_tolerance = st.GetPositive("convergence_tolerance");

    const ConfigNode ts = root->Child("targetsets");
    ts.RejectUnknownKeys({"grid", "steps_after", "convergence_tolerance", "shrink_margin",
                          "check_stumble_step", "k_extension", "knee_tick"});
    c.target_sets.grid = ts.GetInt("grid");
    c.target_sets.steps_after = ts.GetInt("steps_after");
    c.target_sets.convergence_tolerance = ts.GetPositive("convergence_tolerance");
    c.target_sets.shrink_margin = ts.GetDoubleIn("shrink_margin", 0.0, 1.0);
    c.target_sets.check_stumble_step = ts.GetBoolOr("check_stumble_step", true);
    c.target_sets.k_extension =
        ts.Has("k_extension") ? ts.GetDoubleIn("k_extension", 0.0, 0.5) : 0.0;
    c.knee_tick = ts.Has("knee_tick") ? ts.GetDoubleIn("knee_tick", 0.0, 0.1) : 1e-3;
    c.target_sets.stumble_run.steps_after = c.stumble_run.steps_after;
    c.target_sets.stumble_run.convergence_tolerance = c.stumble_run.convergence_tolerance;
    c.target_sets.stumble_run.strict_contact = c.stumble_run.strict_contact;
    c.target_sets.nominal = c.analysis.controller;
    c.target_sets.Validate();
    return c;
  });
}

stumble::ToeCatchConfig ToeCatchFor(const OfflineConfig& config, const StumbleScenario& scenario,
                                    double step_length) {
  const double span = config.step_length_max - config.step_length_min;
  const double w =
      span > 0 ? std::clamp((step_length - config.step_length_min) / span, 0.0, 1.0) : 0.0;
  stumble::ToeCatchConfig t = scenario.shortest;
  const stumble::ToeCatchConfig& b = scenario.longest;
  auto mix = [w](double x, double y) { return (1 - w) * x + w * y; };
  t.base_of_support_range = mix(t.base_of_support_range, b.base_of_support_range);
  t.recovery_time_fraction = mix(t.recovery_time_fraction, b.recovery_time_fraction);
  t.hold_torque_limit = mix(t.hold_torque_limit, b.hold_torque_limit);
  t.retraction_rate = mix(t.retraction_rate, b.retraction_rate);
  t.torso_kp = mix(t.torso_kp, b.torso_kp);
  t.torso_kd = mix(t.torso_kd, b.torso_kd);
  t.lift_clearance = mix(t.lift_clearance, b.lift_clearance);
  t.lift_time_fraction = mix(t.lift_time_fraction, b.lift_time_fraction);
  return t;
}

stumble::ToeCatchConfig ToeCatchFor(const OfflineConfig& config, double step_length) {
  return ToeCatchFor(config, config.selected, step_length);
}

std::vector<planner::ObstacleGeometry> TripObstacles(
    const OfflineConfig& config, const std::vector<stumble::StepLengthFit>& fits,
    const std::vector<gait::Gait>& gaits) {
  std::vector<planner::ObstacleGeometry> out;
  for (const stumble::StepLengthFit& fit : fits) {
    const stumble::ToeCatchConfig t = ToeCatchFor(config, fit.step_length);
    if (t.catch_model != stumble::CatchModel::kObstacle) return {};
    TRIPRTD_THROW_UNLESS(fit.gait_index >= 0 && fit.gait_index < static_cast<int>(gaits.size()),
                         "TripObstacles: gait " << fit.gait_index << " of step length "
                                                << fit.step_length << " m is not in the library");
    out.push_back({t.obstacle_height_above_toe,
                   t.lift_time_fraction * gaits[static_cast<size_t>(fit.gait_index)].step_time});
  }
  return out;
}

Result<OfflineConfig> WithScenario(const OfflineConfig& config, const std::string& name) {
  const auto it = config.scenarios.find(name);
  if (it == config.scenarios.end()) {
    std::string known;
    for (const auto& [key, unused] : config.scenarios) known += (known.empty() ? "" : ", ") + key;
    return std::unexpected(Error{"'" + name + "' is not one of " + config.file.string() +
                                 "'s stumbles.scenarios (" + known + ")"});
  }
  OfflineConfig out = config;
  SelectScenario(it->second, &out);
  out.section_text["stumbles"] += "\n# selected scenario: " + name + "\n";
  return out;
}

tracking::KneeTrackingSettings KneeTrackingFor(const OfflineConfig& config, double step_length) {
  return tracking::KneeTrackingSettings::FromToeCatch(ToeCatchFor(config, step_length),
                                                      config.knee_tick);
}

}  // namespace triprtd::config
