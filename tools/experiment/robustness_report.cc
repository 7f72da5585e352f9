#include "robustness_report.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>

#include "report.h"

namespace triprtd::experiment {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

nlohmann::json CountsJson(const RobustCounts& c) {
  return {{"trials", c.trials},
          {"trip_rtd_successes", c.trip_rtd},
          {"nominal_successes", c.nominal},
          {"planned", c.planned},
          {"refused", c.refused},
          {"unsound", c.unsound},
          {"unsound_landed_in_target", c.unsound_in_target},
          {"unsound_landed_outside_target", c.unsound_outside_target},
          {"landings", c.landings},
          {"in_reach_at_plan", c.in_reach},
          {"in_target", c.in_target},
          {"max_outside_reach_at_plan", c.max_outside_reach},
          {"max_outside_target", c.max_outside_target}};
}

nlohmann::json TrialJson(const RobustTrial& t) {
  return {{"step", t.step},
          {"k_h_index", t.k_h_index},
          {"k_h", t.k_h},
          {"planned", t.planned},
          {"refused", t.refused},
          {"cause", ToString(t.cause)},
          {"nominal_recovered", t.nominal_recovered},
          {"onset_phase", t.onset_phase},
          {"onset_offset_rad", t.onset_offset},
          {"onset_velocity_offset_rad_s", t.onset_velocity_offset},
          {"failure", t.failure},
          {"landing", LandingJson(t.landing)}};
}

// A failure without its numbers ("step 0: inadmissible_contact (stance foot slips (|Ft|/Fn =
// N))"), so that failures of one kind group together.
std::string FailureKind(const std::string& failure) {
  static const std::regex kNumber("-?[0-9]+\\.[0-9]+(e[-+]?[0-9]+)?");
  return std::regex_replace(failure, kNumber, "N");
}

double Percent(int n, int of) { return of > 0 ? 100.0 * n / of : 0.0; }

// One table row: trials, TRIP-RTD, nominal, planned, refused, unsound (in / outside X_T),
// landings in X_R / X_T, largest distances outside.
std::string Row(const std::string& name, const RobustCounts& c) {
  char line[640];
  std::snprintf(
      line, sizeof line,
      "| %s | %d | %d (%.1f %%) | %d (%.1f %%) | %d | %d (%.1f %%) | **%d** (%d / %d / %d) | "
      "%d / %d of %d | %.4f / %.4f |\n",
      name.c_str(), c.trials, c.trip_rtd, Percent(c.trip_rtd, c.trials), c.nominal,
      Percent(c.nominal, c.trials), c.planned, c.refused, Percent(c.refused, c.trials), c.unsound,
      c.unsound_in_target, c.unsound_outside_target,
      c.unsound - c.unsound_in_target - c.unsound_outside_target, c.in_reach, c.in_target,
      c.landings, c.max_outside_reach, c.max_outside_target);
  return line;
}

}  // namespace

nlohmann::json RobustnessJson(const RobustnessResult& r, const RobustnessSettings& s) {
  nlohmann::json held = nlohmann::json::array();
  for (const HeldOutRun& h : r.held_out) {
    nlohmann::json trials = nlohmann::json::array();
    for (const RobustTrial& t : h.trials) trials.push_back(TrialJson(t));
    held.push_back({{"variant", h.variant.name},
                    {"swing_gain_scale", h.variant.swing_gain_scale},
                    {"reaction_delay_s", h.variant.reaction_delay},
                    {"final_noise_rad", h.variant.final_noise},
                    {"summary", CountsJson(CountTrials(h.trials))},
                    {"trials", trials}});
  }
  nlohmann::json adversarial = nlohmann::json::array();
  int adversarial_unsound = 0, simulations = 0;
  double seconds = 0;
  for (const AdversarialCase& c : r.adversarial) {
    adversarial_unsound += c.unsound + c.onsets_unsound;
    simulations += c.simulations;
    seconds += c.seconds;
    adversarial.push_back(
        {{"step", c.step},
         {"k_h_index", c.k_h_index},
         {"k_p", c.k_p},
         {"worst_k_h", c.worst_k_h},
         {"worst_target_distance",
          std::isfinite(c.worst_distance) ? nlohmann::json(c.worst_distance) : nullptr},
         {"worst_cause", ToString(c.worst_cause)},
         {"unsound", c.unsound},
         {"onsets",
          {{"refused", c.onsets_refused},
           {"planned", c.onsets_planned},
           {"unsound", c.onsets_unsound},
           {"worst_onset_phase", c.onsets_planned ? nlohmann::json(c.worst_onset_phase) : nullptr},
           {"worst_target_distance", c.onsets_planned && std::isfinite(c.worst_onset_distance)
                                         ? nlohmann::json(c.worst_onset_distance)
                                         : nullptr},
           {"worst_cause",
            c.onsets_planned ? nlohmann::json(ToString(c.worst_onset_cause)) : nullptr}}},
         {"simulations", c.simulations},
         {"seconds", c.seconds}});
  }
  nlohmann::json perturbed_trials = nlohmann::json::array();
  for (const RobustTrial& t : r.perturbed.trials) perturbed_trials.push_back(TrialJson(t));
  return {{"settings",
           {{"onsets_per_step", s.onsets_per_step},
            {"perturbation",
             {{"angle_rad", s.perturbation.angle},
              {"velocity_fraction", s.perturbation.velocity},
              {"steps_before", s.perturbation.steps_before},
              {"phase", s.perturbation.phase}}},
            {"onset_region_angle_rad", reach::kOnsetAngleTolerance},
            {"held_out_k_h", s.held_out_k_h},
            {"adversarial_grid", s.adversarial_grid},
            {"adversarial_refine", s.adversarial_refine},
            {"adversarial_onsets", s.adversarial_onsets},
            {"seed", s.seed}}},
          {"perturbed_onsets",
           {{"starts", r.perturbed.starts},
            {"walks_fell", r.perturbed.walks_fell},
            {"fell_before_catch", r.perturbed.no_catch},
            {"max_onset_offset_rad", r.perturbed.max_onset_offset},
            {"max_onset_velocity_offset_rad_s", r.perturbed.max_onset_velocity_offset},
            {"summary", CountsJson(CountTrials(r.perturbed.trials))},
            {"trials", perturbed_trials}}},
          {"held_out_humans", held},
          {"adversarial",
           {{"k_h", adversarial},
            {"unsound", adversarial_unsound},
            {"simulations", simulations},
            {"seconds", seconds}}},
          {"wall_time_s", r.wall_time}};
}

std::string RobustnessMarkdown(const RobustnessResult& r, const RobustnessSettings& s) {
  std::ostringstream md;
  char text[2048];
  const RobustCounts p = CountTrials(r.perturbed.trials);
  md << "\n## Robustness: off-nominal onsets, held-out humans, an adversarial audit\n\n";
  std::snprintf(
      text, sizeof text,
      "The paper's trials start on the nominal orbit with the human that labelled the target "
      "sets. Here the guarantee is tried off it. **Onset region**: the planner accepts an onset "
      "whose every angle lies within %.1f° of the step length's fitted onset — where the "
      "reachable sets are built and tested (reach.md) — and refuses the rest (the system then "
      "keeps the nominal knee). **Perturbed onsets**: %d starts per step length, the gait's "
      "fixed point with each angle offset uniformly in ±%.1f° and each velocity scaled by "
      "1 ± %.0f %%, walked %d nominal steps, and the catch at s = 0.6 ± %.2f (the obstacle met "
      "earlier or later; the fits were made at 0.6); at every K̄h one k_h drawn, the planner given "
      "the "
      "onset measured at the catch (through the deployment too: q0 and q̇0 on StumbleEvent). "
      "%d starts drawn, %d of them fell in the walk before the stumble (the gait's own "
      "basin: drawn again), %d trials fell before the catch; at the catch the largest angle "
      "offset from the fitted onset was %.2f° and the largest velocity offset %.2f rad/s. The "
      "reachable sets take q0 and not q̇0 — the fits assume the "
      "nominal onset's velocities — so the region is in angles only, and the unsound count "
      "below is what the velocities the sets cannot see cost.\n\n",
      reach::kOnsetAngleTolerance * kDeg, s.onsets_per_step, s.perturbation.angle * kDeg,
      100 * s.perturbation.velocity, s.perturbation.steps_before, s.perturbation.phase,
      r.perturbed.starts, r.perturbed.walks_fell, r.perturbed.no_catch,
      r.perturbed.max_onset_offset * kDeg, r.perturbed.max_onset_velocity_offset);
  md << text;
  md << "| trials | n | TRIP-RTD successes | nominal-knee successes | planned | refused "
        "(outside the region) | **unsound** (landed in / outside X_T / fell before heel strike) | "
        "landings in X_R(k_p*) / "
        "X_T | largest distance outside X_R / X_T |\n|---|---|---|---|---|---|---|---|---|\n";
  md << Row("perturbed onsets", p);
  // The perturbed onsets by how far the onset's angles were from the fitted onset.
  const double edges[] = {0.0, 0.5, 1.0, 2.0, 1e9};
  for (int b = 0; b < 4; ++b) {
    std::vector<RobustTrial> bin;
    for (const RobustTrial& t : r.perturbed.trials) {
      const double deg = t.onset_offset * kDeg;
      if (deg >= edges[b] && deg < edges[b + 1]) bin.push_back(t);
    }
    const std::string name = b < 3 ? "… onset angles " + std::to_string(edges[b]).substr(0, 3) +
                                         "–" + std::to_string(edges[b + 1]).substr(0, 3) + "° off"
                                   : "… onset angles beyond 2° off";
    md << Row(name, CountTrials(bin));
  }
  for (const HeldOutRun& h : r.held_out)
    md << Row("held-out human " + h.variant.name, CountTrials(h.trials));
  std::snprintf(
      text, sizeof text,
      "\nTRIP-RTD without a plan (refused, or no feasible K̄p) keeps the nominal knee, so its "
      "outcome there is the nominal knee's. **Held-out humans** were never used to build the "
      "library, fit the trajectories or label X_T (stumble/human_variant.h; "
      "tests/lint/held_out_test.sh checks that nothing offline can see them): every feasible "
      "K̄h of the experiment, %d k_h each, ends included. `gains` scales the swing hip/knee PD, "
      "`delay` is the human's reaction after s reaches the release phase [s], `noise` offsets "
      "the final swing hip and knee uniformly in ±noise [rad]. An unsound trial that landed "
      "inside X_T says X_T's label was wrong for that human (the walk from there fell); one "
      "outside says the plan's guarantee did not hold at heel strike. Distances are signed "
      "(< 0 inside), in X_T's plane (m; m per unit τ).\n\n",
      s.held_out_k_h);
  md << text;
  std::map<std::string, int> why;
  for (const RobustTrial& t : r.perturbed.trials)
    if (t.unsound()) ++why[FailureKind(t.failure)];
  for (const HeldOutRun& h : r.held_out)
    for (const RobustTrial& t : h.trials)
      if (t.unsound()) ++why[FailureKind(t.failure)];
  if (!why.empty()) {
    md << "How the unsound trials above fell (step 0 is the stumble step; a fall there before "
          "the heel strike is outside what any heel-strike set covers):\n\n";
    for (const auto& [kind, n] : why) md << "- " << n << " × " << kind << "\n";
    md << "\n";
  }
  int unsound = 0, simulations = 0;
  double seconds = 0;
  md << "**Adversarial audit** (" << s.adversarial_grid << " k_h over each feasible K̄h, then "
     << s.adversarial_refine
     << " more around the worst: the largest signed distance to X_T, a fall worst of all; then "
        "at the worst k_h the catch at "
     << s.adversarial_onsets << " phases over s = 0.6 ± " << s.perturbation.phase
     << ", each planned from its measured q0):\n\n"
     << "| step | K̄h | k_p* | worst k_h | its distance to X_T | its cause | unsound (k_h "
        "search) | onsets refused / planned / unsound | worst onset: s, distance, cause | "
        "simulations | s |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto distance = [](double d) {
    if (!std::isfinite(d)) return std::string("no heel strike");
    char number[32];
    std::snprintf(number, sizeof number, "%.4f", d);
    return std::string(number);
  };
  for (const AdversarialCase& c : r.adversarial) {
    unsound += c.unsound + c.onsets_unsound;
    simulations += c.simulations;
    seconds += c.seconds;
    std::string worst_onset = "—";
    if (c.onsets_planned > 0) {
      std::snprintf(text, sizeof text, "%.3f, %s, %s", c.worst_onset_phase,
                    distance(c.worst_onset_distance).c_str(),
                    std::string(ToString(c.worst_onset_cause)).c_str());
      worst_onset = text;
    }
    std::snprintf(text, sizeof text,
                  "| %d | %d | %.3f | %.4f | %s | %s | %d | %d / %d / %d | %s | %d | %.2f |\n",
                  c.step, c.k_h_index, c.k_p, c.worst_k_h, distance(c.worst_distance).c_str(),
                  std::string(ToString(c.worst_cause)).c_str(), c.unsound, c.onsets_refused,
                  c.onsets_planned, c.onsets_unsound, worst_onset.c_str(), c.simulations,
                  c.seconds);
    md << text;
  }
  std::snprintf(text, sizeof text,
                "\nAdversarial audit: **%d unsound** among %d simulations over %zu K̄h, %.1f s "
                "(%s, this machine).\n\n",
                unsound, simulations, r.adversarial.size(), seconds, r.where.c_str());
  md << text;
  md << "**What the gap between X_R(k_p*) and the trials is**: X_R encloses the desired "
        "trajectories (the fits at k_h and k_p*). A trial's knee follows q̃_p(τ; k_p*) through a "
        "sampled-data PD at 1 kHz (tracking error); its human is the simulated human, not the "
        "fit (fit error, and more for a held-out human or an onset off the orbit: the fit's "
        "joint changes are added to the measured q0, but the human aims at absolute final "
        "angles); X_R is thin along k_p, so errors of millimetres put a landing outside it. "
        "Landing inside X_T is what the walk on needs; the cause column is the verdict.\n";
  std::snprintf(text, sizeof text, "\nRobustness wall time %.1f s.\n", r.wall_time);
  md << text;
  return md.str();
}

}  // namespace triprtd::experiment
