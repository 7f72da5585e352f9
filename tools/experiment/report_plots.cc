#include "report_plots.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>

#include "plot.h"
#include "trajectory_writer.h"
#include "triprtd/common/check.h"

namespace triprtd::experiment {
namespace {

void WritePolygon(std::ofstream& out, const std::vector<Eigen::Vector2d>& v) {
  for (const Eigen::Vector2d& p : v) out << p.x() << "," << p.y() << "\n";
  if (!v.empty()) out << v[0].x() << "," << v[0].y() << "\n";
}

// gnuplot's `dir` variable: the scripts' folder with a trailing slash (for common.gp).
std::string ScriptDir(const std::filesystem::path& plot_dir) {
  std::string scripts = plot_dir.string();
  if (!scripts.empty() && scripts.back() != '/') scripts += '/';
  return scripts;
}

// Runs plot_dir/script with `vars` once its data is written; a picture that cannot be drawn is
// a printed warning naming `png`, not an error.
void Draw(bool data_written, const std::string& png, const std::string& vars,
          const std::filesystem::path& plot_dir, const std::string& script,
          const std::filesystem::path& plots) {
  if (!data_written) {
    std::printf("    warning: %s not drawn: cannot write its data in %s\n", png.c_str(),
                plots.c_str());
  } else if (Result<void> ran = simulate::RunGnuplotScript("gnuplot", vars, plot_dir / script,
                                                           plots / "gnuplot.log");
             !ran) {
    std::printf("    warning: %s not drawn: %s\n", png.c_str(), ran.error().message.c_str());
  }
}

// The swing foot's height over the stumble step for the plan of `r`: the clearance slices'
// reachable set at k_p*, the fitted trajectories of K̄h's ends and middle, the ground and the
// obstacle's top (plots/swing_clearance.png).
void DrawSwingClearance(const biped::BipedModel& model, const std::vector<StepLengthInputs>& steps,
                        const KhResult& r, const ExperimentSettings& settings,
                        const std::filesystem::path& plots, const std::filesystem::path& plot_dir) {
  const StepLengthInputs& in = steps[r.step];
  const planner::StepSafety safety = MakeStepSafety(model, steps, settings);
  const reach::Subinterval kp = reach::UniformSubinterval(r.k_p_index, settings.subintervals);
  const biped::Vec5& q0 = in.fit->onset_state.q;
  planner::SafetyRequest request = settings.safety;
  request.ground_clearance = true;  // the picture shows the set even where it is not asked
  const planner::SafetyRows rows =
      ValueOrThrow(safety.Rows(r.step, q0, r.k_h, kp, request), "the clearance plot's sets");
  const double kappa = kp.Factor(r.k_p);
  const auto at = [&](const std::array<double, 3>& c) {
    return c[0] + (c[1] + c[2] * kappa) * kappa;
  };
  const std::string prefix = (plots / "swing_clearance").string();
  std::ofstream sets(prefix + ".sets.csv"), paths(prefix + ".paths.csv");
  sets << "tau_lo,tau_hi,lower,upper,required,over_obstacle\n";
  for (const planner::ClearanceSlice& c : rows.clearance) {
    sets << c.tau_lo << "," << c.tau_hi << "," << at(c.lower) << "," << at(c.upper) << ","
         << (c.over_obstacle ? c.required : 0.0) << "," << c.over_obstacle << "\n";
  }
  paths << "tau,y_lo,y_mid,y_hi\n";
  for (int i = 0; i <= 200; ++i) {
    const double tau = 0.5 + 0.5 * i / 200.0;
    paths << tau;
    for (double k_h : {r.k_h.lo, r.k_h.mid(), r.k_h.hi}) {
      const biped::Vec5 q = q0 + in.fit->Offset(tau, k_h, r.k_p);
      paths << "," << model.Position(biped::Point::kSwingFoot, q, true).y();
    }
    paths << "\n";
  }
  sets.close();
  paths.close();
  double top = 0.0;
  if (!settings.obstacles.empty()) {
    top = model.Position(biped::Point::kSwingFoot, q0, true).y() +
          settings.obstacles[static_cast<size_t>(r.step)].height_above_toe;
  }
  char title[200];
  std::snprintf(title, sizeof title,
                "swing foot height, step length %.3f m, K_h [%.1f, %.1f], k_p* = %.3f "
                "(%d slices of tau)",
                r.step_length, r.k_h.lo, r.k_h.hi, r.k_p, static_cast<int>(rows.clearance.size()));
  const std::filesystem::path png = plots / "swing_clearance.png";
  const std::string vars = "dir=" + simulate::GnuplotQuote(ScriptDir(plot_dir)) +
                           "; sets=" + simulate::GnuplotQuote(prefix + ".sets.csv") +
                           "; paths=" + simulate::GnuplotQuote(prefix + ".paths.csv") +
                           "; top=" + std::to_string(top) +
                           "; has_obstacle=" + (settings.obstacles.empty() ? "0" : "1") +
                           "; plottitle=" + simulate::GnuplotQuote(title) +
                           "; outfile=" + simulate::GnuplotQuote(png.string());
  Draw(sets && paths, png.filename().string(), vars, plot_dir, "swing_clearance.gp", plots);
}

}  // namespace

void MakeReportPlots(const biped::BipedModel& model, const std::vector<StepLengthInputs>& steps,
                     const ExperimentResult& result, const ExperimentSettings& settings,
                     const std::filesystem::path& dir, const std::filesystem::path& plot_dir) {
  // The feasible K̄h closest to the middle step length and the middle of K_h.
  const KhResult* pick = nullptr;
  double best = 1e9;
  const double mid_step = 0.5 * (steps.size() - 1), mid_kh = 0.5 * (settings.subintervals - 1);
  for (const KhResult& r : result.k_h) {
    const double d = std::abs(r.step - mid_step) + 0.1 * std::abs(r.k_h_index - mid_kh);
    if (r.feasible && d < best) {
      best = d;
      pick = &r;
    }
  }
  if (pick == nullptr) {
    std::printf("    warning: no feasible K_h, no report plots\n");
    return;
  }
  const StepLengthInputs& in = steps[pick->step];
  const std::filesystem::path plots = dir / "plots";
  std::filesystem::create_directories(plots);
  const std::string scripts = ScriptDir(plot_dir);

  DrawSwingClearance(model, steps, *pick, settings, plots, plot_dir);

  // Fig. 2b.
  std::vector<stumble::StepLengthFit> fits;
  for (const StepLengthInputs& s : steps) fits.push_back(*s.fit);
  const reach::HeelStrikeReach reach(model, fits, settings.subintervals);
  const std::filesystem::path target = plots / "fig2b_target.csv", uni = plots / "fig2b_union.csv",
                              chosen = plots / "fig2b_chosen.csv",
                              landings = plots / "fig2b_landings.csv";
  bool written = false;
  {
    std::ofstream t(target), u(uni), c(chosen);
    t << "x,y\n";
    u << "x,y\n";
    c << "x,y\n";
    WritePolygon(t, in.target->target.vertices);
    for (int ip = 0; ip < settings.subintervals; ++ip) {
      const reach::HeelStrikeSet set =
          ValueOrThrow(reach.Compose(pick->step, in.fit->onset_state.q, pick->k_h,
                                     reach::UniformSubinterval(ip, settings.subintervals)),
                       "Fig. 2b's reachable set");
      WritePolygon(u, reach::Vertices2d(reach::ToZonotope(set.xr)));
      u << "\n";
      if (ip == pick->k_p_index) WritePolygon(c, ReachAtPlan(set, pick->k_p));
    }
    // Where this K̄h's trials landed, and where their desired trajectories would have.
    std::ofstream l(landings);
    l << "x,y,planned_x,planned_y\n";
    for (const Trial& trial : pick->trials) {
      if (!trial.landing) continue;
      l << trial.landing->point.x() << "," << trial.landing->point.y() << ","
        << trial.landing->planned.x() << "," << trial.landing->planned.y() << "\n";
    }
    t.close();
    u.close();
    c.close();
    l.close();
    written = t && u && c && l;
  }
  char title[160];
  std::snprintf(title, sizeof title, "step length %.3f m, K_h [%.1f, %.1f], k_p* = %.3f",
                pick->step_length, pick->k_h.lo, pick->k_h.hi, pick->k_p);
  const std::string vars =
      "dir=" + simulate::GnuplotQuote(scripts) +
      "; target=" + simulate::GnuplotQuote(target.string()) +
      "; union=" + simulate::GnuplotQuote(uni.string()) +
      "; chosen=" + simulate::GnuplotQuote(chosen.string()) +
      "; landings=" + simulate::GnuplotQuote(landings.string()) +
      "; outfile=" + simulate::GnuplotQuote((plots / "fig2b_reachable_sets.png").string()) +
      "; plottitle=" + simulate::GnuplotQuote(title);
  Draw(written, "fig2b_reachable_sets.png", vars, plot_dir, "reachable_sets.gp", plots);

  // Fig. 3: the middle of K̄h, TRIP-RTD against the nominal knee.
  stumble::StumbleRunSettings run = settings.trial;
  run.steps_after = 3;
  run.sample_interval = 0.004;
  const double k_h = pick->k_h.mid();
  for (const auto& [name, spec] :
       {std::pair{"fig3_trip_rtd", TripRtdStumble(in, k_h, pick->k_h.mid(), pick->k_p)},
        std::pair{"fig3_nominal", stumble::StumbleSpec::Nominal(k_h)}}) {
    const stumble::StumbleOutcome o =
        stumble::SimulateStumble(model, *in.gait, in.toe_catch, spec, run);
    const std::filesystem::path sub = plots / name;
    std::filesystem::create_directories(sub);
    (void)simulate::WriteTrajectoryCsv(sub / "trajectory.csv", model, o.result);
    simulate::PlotOptions options;
    options.plot_dir = plot_dir;
    options.strobe_interval = 0.05;
    for (const simulate::PlotFailure& f :
         simulate::MakePlots(model, o.result, sub, options).failures) {
      std::printf("    warning: %s not drawn: %s\n", f.file.c_str(), f.message.c_str());
    }
    std::printf("  %s: %s\n", name, o.recovered ? "recovered" : o.failure.c_str());
  }
}

void MakeRobustnessPlot(const biped::BipedModel& model, const std::vector<StepLengthInputs>& steps,
                        const ExperimentResult& result, const RobustnessResult& robust,
                        const ExperimentSettings& settings, const std::filesystem::path& dir,
                        const std::filesystem::path& plot_dir) {
  // (step, K̄h) → the points: x, y, kind (0 nominal onset, 1 perturbed, 2 held-out, 3 unsound).
  std::map<std::pair<int, int>, std::vector<Eigen::Vector3d>> points;
  const auto add = [&](int step, int ih, const std::optional<Landing>& l, bool unsound, int kind) {
    if (l) points[{step, ih}].emplace_back(l->point.x(), l->point.y(), unsound ? 3 : kind);
  };
  for (const RobustTrial& t : robust.perturbed.trials)
    add(t.step, t.k_h_index, t.landing, t.unsound(), 1);
  for (const HeldOutRun& h : robust.held_out)
    for (const RobustTrial& t : h.trials) add(t.step, t.k_h_index, t.landing, t.unsound(), 2);
  std::vector<const KhResult*> picks;
  for (const KhResult& r : result.k_h)
    if (r.feasible && points.contains({r.step, r.k_h_index})) picks.push_back(&r);
  std::sort(picks.begin(), picks.end(), [&](const KhResult* a, const KhResult* b) {
    return points[{a->step, a->k_h_index}].size() > points[{b->step, b->k_h_index}].size();
  });
  if (picks.size() > 4) picks.resize(4);
  if (picks.empty()) {
    std::printf("    warning: no robustness landing on a feasible K_h, no robustness plot\n");
    return;
  }
  std::vector<stumble::StepLengthFit> fits;
  for (const StepLengthInputs& s : steps) fits.push_back(*s.fit);
  const reach::HeelStrikeReach reach(model, fits, settings.subintervals);
  const std::filesystem::path plots = dir / "plots";
  std::filesystem::create_directories(plots);
  const std::string prefix = (plots / "robustness").string();
  std::ofstream titles(prefix + ".titles.txt");
  bool written = static_cast<bool>(titles);
  for (std::size_t i = 0; i < picks.size(); ++i) {
    const KhResult& r = *picks[i];
    const StepLengthInputs& in = steps[r.step];
    const std::string f = prefix + "." + std::to_string(i + 1);
    std::ofstream t(f + ".target.csv"), x(f + ".reach.csv"), p(f + ".points.csv");
    t << "x,y\n";
    x << "x,y\n";
    p << "x,y,kind\n";
    WritePolygon(t, in.target->target.vertices);
    WritePolygon(x, ReachAtPlan(ValueOrThrow(reach.Compose(r.step, in.fit->onset_state.q, r.k_h,
                                                           reach::UniformSubinterval(
                                                               r.k_p_index, settings.subintervals)),
                                             "the robustness plot's reachable set"),
                                r.k_p));
    for (const Trial& trial : r.trials) {
      if (trial.landing)
        p << trial.landing->point.x() << "," << trial.landing->point.y() << ","
          << (trial.cause == TrialCause::kFellPlanned ? 3 : 0) << "\n";
    }
    for (const Eigen::Vector3d& q : points[{r.step, r.k_h_index}])
      p << q.x() << "," << q.y() << "," << static_cast<int>(q.z()) << "\n";
    char title[160];
    std::snprintf(title, sizeof title, "step length %.3f m, K_h [%.1f, %.1f], k_p* = %.3f",
                  r.step_length, r.k_h.lo, r.k_h.hi, r.k_p);
    titles << title << "\n";
    t.close();
    x.close();
    p.close();
    written = written && t && x && p;
  }
  titles.close();
  const std::string scripts = ScriptDir(plot_dir);
  const std::filesystem::path png = plots / "robustness_landings.png";
  const std::string vars = "dir=" + simulate::GnuplotQuote(scripts) +
                           "; prefix=" + simulate::GnuplotQuote(prefix) +
                           "; titles=" + simulate::GnuplotQuote(prefix + ".titles.txt") +
                           "; panels=" + std::to_string(picks.size()) +
                           "; outfile=" + simulate::GnuplotQuote(png.string());
  Draw(written && titles, png.filename().string(), vars, plot_dir, "robustness_landings.gp", plots);
}

}  // namespace triprtd::experiment
