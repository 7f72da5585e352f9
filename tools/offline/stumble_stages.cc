#include "stumble_stages.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "plot.h"
#include "stage_support.h"
#include "trajectory_writer.h"
#include "triprtd/biped/params.h"
#include "triprtd/bundle/manifest.h"
#include "triprtd/common/check.h"
#include "triprtd/gait/gait_io.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set_io.h"

namespace triprtd::offline {
namespace {

Result<std::vector<gait::Gait>> LoadGaits(const StageOptions& options) {
  return gait::LoadGaitLibrary(options.bundle_dir / gait::kGaitFileName);
}

void PlotStumbleExample(const biped::BipedModel& model, const gait::Gait& gait,
                        const stumble::ToeCatchConfig& toe, const stumble::RecoveryTrial& trial,
                        const OfflineConfig& config, const StageOptions& options) {
  const std::filesystem::path dir = options.bundle_dir / "plots" / "stumble_example";
  std::filesystem::create_directories(dir);
  stumble::StumbleRunSettings run = config.stumble_run;
  run.steps_after = 3;
  run.sample_interval = 0.004;
  for (const auto& [name, knee] :
       {std::pair<std::string, std::optional<stumble::KneeVelocityPlan>>{"recovery", trial.knee},
        {"nominal_knee", std::nullopt}}) {
    const stumble::StumbleOutcome o = stumble::SimulateStumble(
        model, gait, toe, stumble::StumbleSpec::Planned(trial.k, knee), run);
    const std::filesystem::path sub = dir / name;
    std::filesystem::create_directories(sub);
    (void)simulate::WriteTrajectoryCsv(sub / "trajectory.csv", model, o.result);
    simulate::PlotOptions plot;
    plot.plot_dir = options.plot_dir;
    plot.strobe_interval = 0.05;
    for (const simulate::PlotFailure& f :
         simulate::MakePlots(model, o.result, sub, plot).failures) {
      std::printf("    warning: %s not drawn: %s\n", f.file.c_str(), f.message.c_str());
    }
  }
}

std::string Sci(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2g", v);
  return text;
}

// Min/max of a quantity over trials.
struct Span {
  double lo = std::numeric_limits<double>::infinity(),
         hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  std::string Text(int digits) const {
    return lo > hi ? "—" : Fixed(lo, digits) + " … " + Fixed(hi, digits);
  }
};

// The catch itself, over the library's planned trials and the same stumbles with the nominal
// knee: what the obstacle did (DESIGN.md §3) and where the falls happened.
std::string CatchSummary(const biped::BipedModel& model, const OfflineConfig& config,
                         const std::vector<stumble::StepLengthRecoveries>& library) {
  std::ostringstream md;
  md << "\n## The catch (scenario `" << config.scenario << "`, "
     << stumble::ToString(config.toe_catch.catch_model) << ")\n\n";
  Span drift, impulse, stance_t, stance_n, force, fn, ratio, pitch, lowest, contact;
  int impacts = 0, second = 0, cleared = 0, trials = 0;
  std::map<std::string, int> phases[2];  // planned, nominal
  for (const stumble::StepLengthRecoveries& r : library) {
    for (const stumble::RecoveryTrial& t : r.trials) {
      ++trials;
      const stumble::StumbleOutcome& o = t.outcome;
      const double x0 = model.Position(biped::Point::kSwingFoot, o.onset_state.q, true).x();
      double d = 0.0, q1 = o.onset_state.q[biped::kTorso], q1_min = q1;
      for (const biped::Sample& s : o.result.samples) {
        if (s.step_index == 0) q1_min = std::min(q1_min, s.x.q[biped::kTorso]);
        if (s.t < o.times.onset || s.t > o.times.release) continue;
        d = std::max(d, std::abs(model.Position(biped::Point::kSwingFoot, s.x.q, true).x() - x0));
        q1 = s.x.q[biped::kTorso];
      }
      drift.Add(d);
      pitch.Add(q1 - o.onset_state.q[biped::kTorso]);
      lowest.Add(q1_min - o.onset_state.q[biped::kTorso]);
      const biped::ObstacleRecord& face = o.result.obstacle;
      if (face.placed) {
        impacts += face.impacts >= 1;
        second += face.impacts > 1;
        cleared += face.cleared;
        impulse.Add(face.impulse_x);
        stance_t.Add(face.stance_impulse.x());
        stance_n.Add(face.stance_impulse.y());
        force.Add(face.min_force_x);
        force.Add(face.max_force_x);
        fn.Add(face.min_stance_normal);
        fn.Add(face.max_stance_normal);
        ratio.Add(face.max_friction_ratio);
        contact.Add(face.contact_time);
      }
      for (int k = 0; k < 2; ++k) {
        const stumble::StumbleOutcome& which = k == 0 ? t.outcome : t.nominal;
        ++phases[k][stumble::ToString(which.failure_phase)];
      }
    }
  }
  md << "| over the " << trials << " planned trials | |\n|---|---|\n"
     << "| toe drift in x, onset to release [m] | " << Sci(drift.lo) << " … " << Sci(drift.hi)
     << " |\n"
     << "| trunk pitch at release − at onset, q_h1 [rad] (negative: forward) | " << pitch.Text(3)
     << " |\n"
     << "| trunk pitch, most forward in the stumble step − at onset [rad] | " << lowest.Text(3)
     << " |\n";
  if (impacts > 0) {
    md << "| toe impulse Λx at the catch [N·s] (≤ 0: pushes only) | " << impulse.Text(3) << " |\n"
       << "| its stance-foot share, tangential / normal [N·s] | " << stance_t.Text(3) << " / "
       << stance_n.Text(3) << " |\n"
       << "| face force on the toe λx while held [N] (≤ 0) | " << force.Text(2) << " |\n"
       << "| stance normal force while held [N] | " << fn.Text(1) << " |\n"
       << "| stance \\|Ft\\|/Fn while held, max [-] (μ = "
       << Fixed(model.params().friction_coefficient, 2) << ") | " << ratio.Text(3) << " |\n"
       << "| time against the face [s] | " << contact.Text(3) << " |\n"
       << "| toe over the face (cleared) / a second catch below its top | " << cleared << " / "
       << second << " of " << impacts << " |\n";
  }
  md << "\nWhere the stumbles that did not recover fell (catch, swing over the obstacle, the "
        "stumble heel strike, the nominal steps after):\n\n| knee | "
        "none (recovered) | catch | swing_over | impact | later_steps "
        "|\n|---|---|---|---|---|---|\n";
  for (int k = 0; k < 2; ++k) {
    md << "| " << (k == 0 ? "planned" : "nominal") << " | ";
    for (const char* phase : {"none", "catch", "swing_over", "impact", "later_steps"}) {
      md << phases[k][phase] << " | ";
    }
    md << "\n";
  }
  return md.str();
}

}  // namespace

int RunStumbleStage(const OfflineConfig& config, const StageOptions& options) {
  Inputs inputs;
  if (std::optional<int> rc =
          BeginStage("stumbles", config, options, {"model", "gaits", "stumbles"},
                     {{gait::kGaitFileName, gait::kGaitFileFormatVersion}},
                     stumble::kStumbleFileName, stumble::kStumbleFileFormatVersion, &inputs)) {
    return *rc;
  }
  const Inputs* in = &inputs;
  Result<std::vector<gait::Gait>> gaits = LoadGaits(options);
  if (!gaits) {
    std::fprintf(stderr, "triprtd_offline: stumbles: %s\n", gaits.error().message.c_str());
    return 2;
  }
  const int n = static_cast<int>(gaits->size());
  // Settings that only make sense against a gait (an obstacle above the hip) are refused here,
  // naming the key, before any search starts.
  for (const gait::Gait& g : *gaits) {
    try {
      stumble::ToeCatchController check(*in->model, g, ToeCatchFor(config, g.step_length),
                                        stumble::StumbleSpec::Nominal(0.5));
    } catch (const ContractViolation& e) {
      std::fprintf(
          stderr,
          "triprtd_offline: stumbles: %s: stumbles.scenarios.%s at step length %.4f m: %s\n",
          config.file.c_str(), config.scenario.c_str(), g.step_length, e.what());
      return 2;
    }
  }
  const int per =
      config.knee_search.configurations * config.knee_search.grid * config.knee_search.grid;
  std::printf(
      "stumbles: %d step lengths x %d final configurations, %d knee plans searched each "
      "(%d simulations), %u threads\n",
      n, config.knee_search.configurations, config.knee_search.grid * config.knee_search.grid,
      n * per, std::max(1u, std::thread::hardware_concurrency()));
  const auto start = Clock::now();
  std::vector<stumble::StepLengthRecoveries> library(n);
  std::mutex print;
  std::atomic<int> grids_done{0};
  ParallelFor(n, [&](int i) {
    const gait::Gait& g = (*gaits)[i];
    library[i] =
        stumble::BuildRecoveries(*in->model, g, i, ToeCatchFor(config, g.step_length),
                                 config.stumble_run, config.knee_search, [&](int, int) {
                                   const int done = ++grids_done;
                                   if (done % 10 != 0) return;
                                   std::lock_guard<std::mutex> lock(print);
                                   std::printf("  %d/%d configuration grids (%.0f s)\n", done,
                                               n * config.knee_search.configurations, Since(start));
                                   std::fflush(stdout);
                                 });
  });
  const double wall = Since(start);

  const std::filesystem::path file = options.bundle_dir / stumble::kStumbleFileName;
  if (Result<void> saved = stumble::SaveRecoveries(file, in->hash, library); !saved) {
    std::fprintf(stderr, "triprtd_offline: %s\n", saved.error().message.c_str());
    return 1;
  }
  if (int rc = Record(options, stumble::kStumbleFileName, stumble::kStumbleFileFormatVersion))
    return rc;

  // Report.
  int recovered = 0, nominal_recovered = 0, total = 0, interpolated = 0;
  std::ostringstream md;
  md << "# Stumble-recovery library\n\n"
     << "Toe catch at s = " << config.toe_catch.onset_phase << "–" << config.toe_catch.release_phase
     << " with the prosthesis in stance; " << config.knee_search.configurations
     << " final configurations per step length. Knee plans: (v_during, v_after) [rad/s] of the "
        "prosthetic stance knee, found by grid search and interpolation in k "
        "(libs/stumble/include/triprtd/stumble/recovery_library.h).\n\n"
     << "| step length [m] | hold [N·m] | plan at k=0 | plan at k=1 | least robustness [cells] | "
        "grid plans recovering | recovered | nominal knee recovered "
        "|\n|---|---|---|---|---|---|---|---|\n";
  std::ostringstream failures;
  for (const stumble::StepLengthRecoveries& r : library) {
    int rec = 0, nom = 0;
    for (const stumble::RecoveryTrial& t : r.trials) {
      rec += t.outcome.recovered;
      nom += t.nominal.recovered;
      interpolated += t.interpolated;
      if (!t.outcome.recovered) {
        failures << "- " << Fixed(r.step_length, 4) << " m, k = " << Fixed(t.k, 3) << ": "
                 << t.outcome.failure << "\n";
      }
    }
    recovered += rec;
    nominal_recovered += nom;
    total += static_cast<int>(r.trials.size());
    md << "| " << Fixed(r.step_length, 4) << " | "
       << Fixed(ToeCatchFor(config, r.step_length).hold_torque_limit, 1) << " | ("
       << Fixed(r.plan_k0.during, 2) << ", " << Fixed(r.plan_k0.after, 2) << ") | ("
       << Fixed(r.plan_k1.during, 2) << ", " << Fixed(r.plan_k1.after, 2) << ") | "
       << r.least_robustness << " | " << r.grid_recovering << "/" << r.grid_plans << " | " << rec
       << "/" << r.trials.size() << " | " << nom << "/" << r.trials.size() << " |\n";
  }
  md << "\n**" << recovered << " of " << total << " recoveries succeed** (" << interpolated
     << " with the interpolated plan, the rest with their own most robust grid plan). "
     << "The nominal phase-based knee recovers " << nominal_recovered << " of " << total
     << " of the same stumbles.\n\nWall time " << Fixed(wall, 1) << " s.\n";
  if (!failures.str().empty()) md << "\nNot recovered:\n" << failures.str();
  md << CatchSummary(*in->model, config, library);
  if (int rc = WriteReportFile(options.bundle_dir / "stumbles.md", md.str())) return rc;

  if (options.plots && !library.empty()) {
    const int mid = n / 2;
    const stumble::StepLengthRecoveries& r = library[mid];
    const stumble::RecoveryTrial& t = r.trials[r.trials.size() / 2];
    std::printf("stumbles: drawing the example stumble (%.3f m, k = %.2f)\n", r.step_length, t.k);
    PlotStumbleExample(*in->model, (*gaits)[mid], ToeCatchFor(config, r.step_length), t, config,
                       options);
  }
  std::printf(
      "stumbles: %d of %d recoveries succeed, nominal knee %d of %d; %.1f s; wrote %s, %s\n",
      recovered, total, nominal_recovered, total, wall, file.c_str(),
      (options.bundle_dir / "stumbles.md").c_str());
  std::printf("%s", failures.str().c_str());
  return recovered == total ? 0 : 3;
}

int RunFitStage(const OfflineConfig& config, const StageOptions& options) {
  Inputs inputs;
  if (std::optional<int> rc =
          BeginStage("fits", config, options, {"model", "stumbles"},
                     {{stumble::kStumbleFileName, stumble::kStumbleFileFormatVersion}},
                     stumble::kFitFileName, stumble::kFitFileFormatVersion, &inputs)) {
    return *rc;
  }
  const Inputs* in = &inputs;
  const auto start = Clock::now();
  Result<std::vector<stumble::StepLengthRecoveries>> library =
      stumble::LoadRecoveries(options.bundle_dir / stumble::kStumbleFileName);
  if (!library) {
    std::fprintf(stderr, "triprtd_offline: fits: %s\n", library.error().message.c_str());
    return 2;
  }
  std::vector<stumble::StepLengthFit> fits;
  std::ostringstream md, problems;
  md << "# Trajectory fits (eq. 9)\n\nVelocity per unit τ, degree 4 in τ and 1 in k on each piece, "
        "fitted on trials 0, 3, 6, 9 of each step length; held-out trials 1, 2, 4, 5, 7, 8.\n\n"
     << "| step length [m] | held-out RMS dq/dτ [rad]: q_h1 | q_h2 | q_h3 | q_h4 | q_p1 | "
        "heel-strike foot error [mm] median / max | duration RMS [ms] "
        "|\n|---|---|---|---|---|---|---|---|\n";
  int index = 0;
  for (const stumble::StepLengthRecoveries& r : *library) {
    std::printf("  [%2d/%zu] %.4f m", ++index, library->size(), r.step_length);
    Result<stumble::StepLengthFit> fit = stumble::FitStepLength(*in->model, r, config.fits);
    if (!fit) {
      std::printf("  no fit: %s\n", fit.error().message.c_str());
      problems << "- " << fit.error().message << "\n";
      continue;
    }
    std::vector<double> e;
    for (double v : fit->heel_strike_error)
      if (std::isfinite(v)) e.push_back(v);
    std::sort(e.begin(), e.end());
    const double median = e.empty() ? NAN : e[e.size() / 2], max = e.empty() ? NAN : e.back();
    std::printf("  held-out RMS max %.3f rad/τ, heel-strike error median %.1f mm max %.1f mm\n",
                *std::max_element(fit->held_out_rms.begin(), fit->held_out_rms.end()), 1e3 * median,
                1e3 * max);
    md << "| " << Fixed(r.step_length, 4);
    for (double v : fit->held_out_rms) md << " | " << Fixed(v, 4);
    md << " | " << Fixed(1e3 * median, 1) << " / " << Fixed(1e3 * max, 1) << " | "
       << Fixed(1e3 * fit->duration_rms, 2) << " |\n";
    fits.push_back(std::move(*fit));
  }
  const double wall = Since(start);
  md << "\nWall time " << Fixed(wall, 2) << " s.\n";
  if (!problems.str().empty()) md << "\nNot fitted:\n" << problems.str();
  const std::filesystem::path file = options.bundle_dir / stumble::kFitFileName;
  if (Result<void> saved = stumble::SaveFits(file, in->hash, fits); !saved) {
    std::fprintf(stderr, "triprtd_offline: %s\n", saved.error().message.c_str());
    return 1;
  }
  if (int rc = Record(options, stumble::kFitFileName, stumble::kFitFileFormatVersion)) return rc;
  if (int rc = WriteReportFile(options.bundle_dir / "fits.md", md.str())) return rc;
  std::printf("fits: %zu of %zu step lengths fitted, %.2f s; wrote %s, %s\n", fits.size(),
              library->size(), wall, file.c_str(), (options.bundle_dir / "fits.md").c_str());
  return fits.size() == library->size() ? 0 : 3;
}

int RunTargetSetStage(const OfflineConfig& config, const StageOptions& options) {
  Inputs inputs;
  if (std::optional<int> rc = BeginStage(
          "targetsets", config, options, {"model", "gaits", "stumbles", "targetsets"},
          {{gait::kGaitFileName, gait::kGaitFileFormatVersion},
           {stumble::kFitFileName, stumble::kFitFileFormatVersion}},
          targetset::kTargetSetFileName, targetset::kTargetSetFileFormatVersion, &inputs)) {
    return *rc;
  }
  const Inputs* in = &inputs;
  Result<std::vector<gait::Gait>> gaits = LoadGaits(options);
  Result<std::vector<stumble::StepLengthFit>> fits =
      stumble::LoadFits(options.bundle_dir / stumble::kFitFileName);
  if (!gaits || !fits) {
    std::fprintf(stderr, "triprtd_offline: targetsets: %s\n",
                 (!gaits ? gaits.error() : fits.error()).message.c_str());
    return 2;
  }
  const int n = static_cast<int>(fits->size());
  const int g = config.target_sets.grid;
  const double e = config.target_sets.k_extension;
  std::printf(
      "targetsets: %d step lengths x %dx%d (k_h, k_p) samples on [%g, %g]^2, each an impact and %d "
      "nominal steps\n",
      n, g, g, -e, 1.0 + e, config.target_sets.steps_after);
  const auto start = Clock::now();
  std::vector<Result<targetset::TargetSet>> sets(n, Fail("not run"));
  std::mutex print;
  std::atomic<int> rows{0};
  ParallelFor(n, [&](int i) {
    const stumble::StepLengthFit& fit = (*fits)[i];
    if (fit.gait_index < 0 || fit.gait_index >= static_cast<int>(gaits->size())) {
      sets[i] =
          Fail("fits.json: gait_index " + std::to_string(fit.gait_index) + " not in gaits.json");
      return;
    }
    targetset::TargetSetSettings settings = config.target_sets;
    settings.toe_catch = ToeCatchFor(config, fit.step_length);
    settings.knee = KneeTrackingFor(config, fit.step_length);
    sets[i] = targetset::BuildTargetSet(
        *in->model, (*gaits)[fit.gait_index], fit, settings, [&](int, int) {
          const int done = ++rows;
          if (done % 21 != 0) return;
          std::lock_guard<std::mutex> lock(print);
          std::printf("  %d/%d grid rows (%.0f s)\n", done, n * g, Since(start));
          std::fflush(stdout);
        });
  });
  const double wall = Since(start);
  std::vector<targetset::TargetSet> ok;
  std::ostringstream md, problems;
  md << "# Target sets X_T\n\nCoordinates (p_sw,x − p_com,x [m], v_com,x per unit τ [m]) at the "
        "fitted heel strike (τ = 1). Hull: CGAL convex hull of the successes; X_T: the hull with "
        "every failure inside cut out by a half-plane (libs/targetset/polygon_set.h, Shrink).\n\n"
     << "| step length [m] | successes | failures in hull | cuts | failures in X_T | successes "
        "lost | hull area | X_T area | X_T vertices | knee correction of successes, max [mrad] | "
        "not "
        "projectable onto the ground |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (int i = 0; i < n; ++i) {
    if (!sets[i]) {
      problems << "- " << sets[i].error().message << "\n";
      continue;
    }
    const targetset::TargetSet& s = *sets[i];
    // The swing-knee projection onto the ground, over the samples that count (successes); a
    // sample the projection cannot place is labelled a failure.
    double correction = 0;
    int unprojectable = 0;
    for (const targetset::LabelledSample& x : s.samples) {
      if (x.success) correction = std::max(correction, std::abs(x.knee_correction));
      unprojectable += x.failure.rfind("fitted heel strike cannot", 0) == 0;
    }
    md << "| " << Fixed(s.step_length, 4) << " | " << s.successes << "/" << s.samples.size()
       << " | " << s.shrink.failures_inside_before << " | " << s.shrink.cuts << " | "
       << s.shrink.failures_inside_after << " | " << s.shrink.successes_lost << " | "
       << Fixed(s.hull.Area(), 6) << " | " << Fixed(s.target.Area(), 6) << " | "
       << s.target.vertices.size() << " | " << Fixed(1e3 * correction, 1) << " | " << unprojectable
       << " |\n";
    std::printf(
        "  %.4f m: %d/%zu successes, %d failures in the hull -> %d in X_T, %zu vertices, area "
        "%.3g\n",
        s.step_length, s.successes, s.samples.size(), s.shrink.failures_inside_before,
        s.shrink.failures_inside_after, s.target.vertices.size(), s.target.Area());
    ok.push_back(s);
  }
  md << "\nWall time " << Fixed(wall, 1) << " s.\n";
  if (!problems.str().empty()) md << "\nNo target set:\n" << problems.str();
  const std::filesystem::path file = options.bundle_dir / targetset::kTargetSetFileName;
  if (Result<void> saved = targetset::SaveTargetSets(file, in->hash, ok); !saved) {
    std::fprintf(stderr, "triprtd_offline: %s\n", saved.error().message.c_str());
    return 1;
  }
  if (int rc =
          Record(options, targetset::kTargetSetFileName, targetset::kTargetSetFileFormatVersion))
    return rc;
  if (int rc = WriteReportFile(options.bundle_dir / "targetsets.md", md.str())) return rc;
  if (options.plots) {
    const std::filesystem::path dir = options.bundle_dir / "plots" / "targetsets";
    std::filesystem::create_directories(dir);
    std::string plot_dir = options.plot_dir.string();
    if (!plot_dir.empty() && plot_dir.back() != '/') plot_dir += '/';
    for (const targetset::TargetSet& s : ok) {
      char name[64];
      std::snprintf(name, sizeof name, "targetset_%02d", s.gait_index);
      const std::filesystem::path samples = dir / (std::string(name) + "_samples.csv");
      const std::filesystem::path hull = dir / (std::string(name) + "_hull.csv");
      {
        std::ofstream out(samples);
        out << "x,y,success\n";
        for (const targetset::LabelledSample& x : s.samples)
          out << x.point.x() << "," << x.point.y() << "," << x.success << "\n";
        std::ofstream h(hull);
        h << "x,y\n";
        for (const targetset::Point2& v : s.target.vertices) h << v.x() << "," << v.y() << "\n";
        if (!s.target.vertices.empty())
          h << s.target.vertices[0].x() << "," << s.target.vertices[0].y() << "\n";
        out.close();
        h.close();
        if (!out || !h) {
          std::printf("    warning: %s not drawn: %s or %s cannot be written\n", name,
                      samples.c_str(), hull.c_str());
          continue;
        }
      }
      const std::string title = "X_T, step length " + Fixed(s.step_length, 3) + " m";
      const std::string vars =
          "dir=" + simulate::GnuplotQuote(plot_dir) +
          "; samples=" + simulate::GnuplotQuote(samples.string()) +
          "; hull=" + simulate::GnuplotQuote(hull.string()) +
          "; outfile=" + simulate::GnuplotQuote((dir / (std::string(name) + ".png")).string()) +
          "; plottitle=" + simulate::GnuplotQuote(title);
      if (Result<void> ran = simulate::RunGnuplotScript(
              "gnuplot", vars, options.plot_dir / "target_set.gp", dir / "gnuplot.log");
          !ran) {
        std::printf("    warning: %s.png not drawn: %s\n", name, ran.error().message.c_str());
      }
    }
  }
  int inside = 0;
  for (const targetset::TargetSet& s : ok) inside += s.shrink.failures_inside_after;
  std::printf("targetsets: %zu of %d step lengths, %d failures inside X_T; %.1f s; wrote %s, %s\n",
              ok.size(), n, inside, wall, file.c_str(),
              (options.bundle_dir / "targetsets.md").c_str());
  std::printf("%s", problems.str().c_str());
  return (static_cast<int>(ok.size()) == n && inside == 0) ? 0 : 3;
}

}  // namespace triprtd::offline
