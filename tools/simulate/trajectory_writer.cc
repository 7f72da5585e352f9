#include "trajectory_writer.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "triprtd/biped/phase.h"

namespace triprtd::simulate {
namespace {

using biped::Point;
using biped::SimulationResult;

Result<std::ofstream> OpenForWriting(const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) {
    return Fail(file.string() + ": cannot open for writing (" + std::strerror(errno) + ")");
  }
  out.precision(std::numeric_limits<double>::max_digits10);
  return out;
}

Result<void> Finish(std::ofstream& out, const std::filesystem::path& file) {
  out.close();
  if (!out) return Fail(file.string() + ": write failed");
  return {};
}

// JSON has no infinity; an unset minimum (no accepted integrator step) becomes null.
nlohmann::json FiniteOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

bool EndedInFall(const SimulationResult& result, std::size_t step) {
  return result.fell() && step + 1 == result.steps.size();
}

}  // namespace

int CompletedSteps(const SimulationResult& result) {
  const int n = static_cast<int>(result.steps.size());
  return result.fell() ? n - 1 : n;
}

Result<void> WriteTrajectoryCsv(const std::filesystem::path& file, const biped::BipedModel& model,
                                const SimulationResult& result) {
  Result<std::ofstream> opened = OpenForWriting(file);
  if (!opened) return std::unexpected(opened.error());
  std::ofstream& out = *opened;

  out << "t,step,prosthesis_in_stance";
  for (const char* name : biped::kCoordinateNames) out << ',' << name;
  for (const char* name : biped::kCoordinateNames) out << ',' << name << "_dot";
  out << ",u_stance_hip,u_swing_hip,u_swing_knee,u_stance_knee,theta,theta_dot,energy,"
         "stance_foot_x,hip_x,hip_y,com_x,com_y,swing_foot_x,swing_foot_y,toe_force_x\n";

  for (const biped::Sample& s : result.samples) {
    const bool pis = s.x.prosthesis_in_stance;
    const auto points = model.AllPositions(s.x.q, pis);
    out << s.t << ',' << s.step_index << ',' << (pis ? 1 : 0);
    for (int i = 0; i < biped::kNq; ++i) out << ',' << s.x.q[i];
    for (int i = 0; i < biped::kNq; ++i) out << ',' << s.x.qd[i];
    for (int i = 0; i < biped::kNu; ++i) out << ',' << s.u[i];
    out << ',' << biped::Phase(s.x.q) << ',' << biped::PhaseRate(s.x.qd) << ','
        << model.TotalEnergy(s.x) << ',' << s.stance_foot_x;
    for (Point p : {Point::kHip, Point::kCom, Point::kSwingFoot}) {
      const biped::Vec2& r = points[static_cast<int>(p)];
      out << ',' << s.stance_foot_x + r.x() << ',' << r.y();
    }
    out << ',' << s.toe_force_x << '\n';
  }
  return Finish(out, file);
}

Result<void> WriteStepsCsv(const std::filesystem::path& file, const SimulationResult& result) {
  Result<std::ofstream> opened = OpenForWriting(file);
  if (!opened) return std::unexpected(opened.error());
  std::ofstream& out = *opened;
  out << "index,prosthesis_in_stance,start_time,end_time,duration,step_length,guard_residual,"
         "impulse_t,impulse_n,impact_admissible,min_normal_force,max_abs_torque,ended_in_fall\n";
  for (std::size_t i = 0; i < result.steps.size(); ++i) {
    const biped::StepRecord& step = result.steps[i];
    out << step.index << ',' << (step.prosthesis_in_stance ? 1 : 0) << ',' << step.start_time << ','
        << step.end_time << ',' << step.duration() << ',' << step.step_length << ','
        << step.guard_residual << ',' << step.impulse.x() << ',' << step.impulse.y() << ','
        << (step.impact_admissible ? 1 : 0) << ',';
    // "nan" rather than "inf" when no accepted integrator step measured the force.
    if (std::isfinite(step.min_normal_force)) {
      out << step.min_normal_force;
    } else {
      out << "nan";
    }
    out << ',' << step.max_abs_torque << ',' << (EndedInFall(result, i) ? 1 : 0) << '\n';
  }
  return Finish(out, file);
}

Result<void> WriteSummaryJson(const std::filesystem::path& file, const SimulateConfig& config,
                              const SimulationResult& result, const RunStats& stats) {
  nlohmann::json steps = nlohmann::json::array();
  for (std::size_t i = 0; i < result.steps.size(); ++i) {
    const biped::StepRecord& step = result.steps[i];
    steps.push_back({{"index", step.index},
                     {"prosthesis_in_stance", step.prosthesis_in_stance},
                     {"start_time", step.start_time},
                     {"end_time", step.end_time},
                     {"duration", step.duration()},
                     {"step_length", step.step_length},
                     {"impact_admissible", step.impact_admissible},
                     {"min_normal_force", FiniteOrNull(step.min_normal_force)},
                     {"max_abs_torque", step.max_abs_torque},
                     {"ended_in_fall", EndedInFall(result, i)}});
  }
  const nlohmann::json summary = {
      {"config", config.source},
      {"params_file", config.params_file.string()},
      {"parameter_set", config.parameter_set},
      {"status", biped::ToString(result.status)},
      {"fell", result.fell()},
      {"fall_reason", biped::ToString(result.fall_reason)},
      {"fall_detail", result.fall_detail},
      {"completed_steps", CompletedSteps(result)},
      {"steps", steps},
      {"final_time", result.final_time},
      {"final_stance_foot_x", result.final_stance_foot_x},
      {"rhs_evaluations", result.rhs_evaluations},
      {"integrator_steps", result.integrator_steps},
      {"samples", result.samples.size()},
      {"wall_time", stats.wall_time},
      {"real_time_factor", stats.real_time_factor()},
  };
  Result<std::ofstream> opened = OpenForWriting(file);
  if (!opened) return std::unexpected(opened.error());
  *opened << summary.dump(2) << '\n';
  return Finish(*opened, file);
}

}  // namespace triprtd::simulate
