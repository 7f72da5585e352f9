#include "triprtd/gait/gait_io.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "triprtd/common/file_io.h"

namespace triprtd::gait {
namespace {

using nlohmann::json;

template <typename Vector>
json ToJson(const Vector& v) {
  json out = json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

json GaitToJson(const Gait& g) {
  json alpha = json::array();
  for (int r = 0; r < g.alpha.rows(); ++r) alpha.push_back(ToJson(g.alpha.row(r)));
  json ff = json::array();
  for (const biped::Torques& u : g.feedforward) ff.push_back(ToJson(u));
  return {{"step_length", g.step_length},
          {"alpha", alpha},
          {"theta_plus", g.theta_plus},
          {"theta_minus", g.theta_minus},
          {"zeta_plus", g.zeta_plus},
          {"zeta_minus", g.zeta_minus},
          {"zero_dynamics_multiplier", g.zero_dynamics_multiplier},
          {"cost", g.cost},
          {"step_time", g.step_time},
          {"feedforward", ff}};
}

Gait GaitFromJson(const json& j) {
  Gait g;
  g.step_length = j.at("step_length").get<double>();
  const json& alpha = j.at("alpha");
  if (alpha.size() != 4) throw std::runtime_error("alpha: expected 4 rows");
  for (int r = 0; r < 4; ++r) {
    if (alpha[r].size() != kBezierDegree + 1) throw std::runtime_error("alpha: expected 6 columns");
    for (int c = 0; c <= kBezierDegree; ++c) g.alpha(r, c) = alpha[r][c].get<double>();
  }
  g.theta_plus = j.at("theta_plus").get<double>();
  g.theta_minus = j.at("theta_minus").get<double>();
  g.zeta_plus = j.at("zeta_plus").get<double>();
  g.zeta_minus = j.at("zeta_minus").get<double>();
  g.zero_dynamics_multiplier = j.at("zero_dynamics_multiplier").get<double>();
  g.cost = j.at("cost").get<double>();
  g.step_time = j.at("step_time").get<double>();
  for (const json& u : j.at("feedforward")) {
    if (u.size() != 4) throw std::runtime_error("feedforward: expected 4 torques per row");
    g.feedforward.emplace_back(u[0].get<double>(), u[1].get<double>(), u[2].get<double>(),
                               u[3].get<double>());
  }
  if (!(g.theta_minus > g.theta_plus) || !(g.zeta_plus > 0)) {
    throw std::runtime_error("inconsistent gait (theta_minus <= theta_plus or zeta_plus <= 0)");
  }
  return g;
}

json ChecksToJson(const GaitEntry& e) {
  json multipliers = json::array();
  for (const auto& z : e.analysis.multipliers) multipliers.push_back(std::abs(z));
  return {{"ipopt_status", e.report.status},
          {"ipopt_iterations", e.report.iterations},
          {"ipopt_wall_time_s", e.report.wall_time},
          {"max_constraint_violation", e.report.max_constraint_violation},
          {"fixed_point_residual_scaled", e.analysis.fixed_point_residual},
          {"gait_step_residual_scaled", e.analysis.gait_step_residual},
          {"gait_to_fixed_point_scaled", e.analysis.gait_to_fixed_point},
          {"spectral_radius", e.analysis.spectral_radius},
          {"multiplier_magnitudes", multipliers},
          {"max_abs_torque_Nm", e.analysis.max_abs_torque},
          {"min_normal_force_N", e.analysis.min_normal_force},
          {"phase_monotonic", e.analysis.phase_monotonic},
          {"perturbed_distance_plus", e.analysis.perturbed_distance_plus},
          {"perturbed_distance_minus", e.analysis.perturbed_distance_minus},
          {"fixed_point_q", ToJson(e.analysis.fixed_point.q)},
          {"fixed_point_qd", ToJson(e.analysis.fixed_point.qd)}};
}

}  // namespace

Result<void> SaveGaitLibrary(const std::filesystem::path& file, const std::string& parameter_set,
                             const std::vector<GaitEntry>& entries) {
  json root = {{"format", "triprtd.gaits"},
               {"format_version", kGaitFileFormatVersion},
               {"parameter_set", parameter_set},
               {"gaits", json::array()}};
  for (const GaitEntry& e : entries) {
    json item = {{"step_length", e.step_length}, {"ok", e.ok}, {"error", e.error}};
    if (e.report.converged) {
      item["gait"] = GaitToJson(e.gait);
      item["checks"] = ChecksToJson(e);
    }
    root["gaits"].push_back(item);
  }
  // Non-finite values (an inf perturbation distance after a fall) are written as null.
  const std::string text = root.dump(1, ' ', false, json::error_handler_t::replace);
  return WriteFileAtomically(file, text + "\n");
}

Result<std::vector<Gait>> LoadGaitLibrary(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return Fail(file.string() + ": cannot open the gait library");
  json root;
  try {
    root = json::parse(in);
  } catch (const json::exception& e) {
    return Fail(file.string() + ": not valid JSON: " + e.what());
  }
  std::vector<Gait> gaits;
  try {
    if (root.at("format").get<std::string>() != "triprtd.gaits") {
      return Fail(file.string() + ": format: expected triprtd.gaits");
    }
    const int version = root.at("format_version").get<int>();
    if (version != kGaitFileFormatVersion) {
      return Fail(file.string() + ": format_version " + std::to_string(version) +
                  ", this build reads " + std::to_string(kGaitFileFormatVersion));
    }
    int index = 0;
    for (const json& item : root.at("gaits")) {
      try {
        if (item.at("ok").get<bool>()) gaits.push_back(GaitFromJson(item.at("gait")));
      } catch (const std::exception& e) {
        return Fail(file.string() + ": gaits[" + std::to_string(index) + "]: " + e.what());
      }
      ++index;
    }
  } catch (const json::exception& e) {
    return Fail(file.string() + ": " + e.what());
  }
  return gaits;
}

}  // namespace triprtd::gait
