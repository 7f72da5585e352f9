#pragma once
/// The paper's experiment (Sec. IV, DESIGN.md §7), in one process: for every step length and
/// K̄h subinterval, solve the 10 K̄p subproblems one after another (exact path, and Ipopt for
/// comparison), take the first feasible answer in K̄p order as k_p* (the paper: "any feasible";
/// measured: picking the largest heel-strike margin instead gave 16 unsound plans, not 5 — the
/// margin in X_T says nothing about slipping during the step), and simulate stumbles on the full
/// model for sampled k_h — the simulated human of the stumble library recovering toward k_h, the
/// prosthetic knee tracking q̃_p(τ; k_p*) through the phase θ (eq. 8) — against the nominal knee. An
/// audit simulates more k_h (both ends of K̄h included) for every plan, and an oracle searches a k_p
/// grid for every K̄h to tell how many K̄h some k_p would have saved.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "triprtd/experiment/landing.h"
#include "triprtd/gait/gait.h"
#include "triprtd/planner/planner.h"
#include "triprtd/reach/heel_strike_set.h"
#include "triprtd/stumble/stumble_fits.h"
#include "triprtd/stumble/toe_catch.h"
#include "triprtd/targetset/target_set.h"
#include "triprtd/tracking/knee_tracker.h"

namespace triprtd::experiment {

struct ExperimentSettings {
  int subintervals = 10;  ///< K_h and K_p are split into this many
  int sampled_k_h = 3;    ///< per feasible K̄h (the paper's count)
  int audit_k_h = 20;     ///< per feasible K̄h, endpoints included, >= 2
  int oracle_grid = 21;   ///< k_p values of the oracle per K̄h (0 = no oracle)
  bool ipopt = true;      ///< also solve every subproblem with Ipopt
  planner::IpoptSettings ipopt_settings;
  std::uint64_t seed = 1;
  stumble::StumbleRunSettings trial;  ///< judged at the full μ (friction_utilisation 1)
  /// Only these step-length indices (empty: all) — short runs, e.g. the deployment's system
  /// test; the others are left out of the result.
  std::vector<int> only_steps;
  /// Only these K̄h indices of each step length (empty: all) — e.g. one planning round and its
  /// trials for a recorded fixture. The sampled k_h of the rounds run are drawn as if the
  /// others were left out, so they differ from a full run's.
  std::vector<int> only_k_h;
  /// The constraints over the whole step every subproblem certifies with the heel strike
  /// (planner/step_safety.h; the knee limits are the trials' tracker envelope). The obstacle's
  /// clearance needs `obstacles`; the default asks for it only where the caller gives
  /// them (tools/experiment does, from the config's scenario).
  planner::SafetyRequest safety;
  std::vector<planner::ObstacleGeometry> obstacles;  ///< one per step length, or none
  planner::StepSafetySettings step_safety;
  /// Throws ContractViolation naming the bad field.
  void Validate() const;
};

/// The inputs of one step length.
struct StepLengthInputs {
  const gait::Gait* gait = nullptr;
  const stumble::StepLengthFit* fit = nullptr;
  const targetset::TargetSet* target = nullptr;
  stumble::ToeCatchConfig toe_catch;
  tracking::KneeTrackingSettings knee;  ///< as the target sets were labelled
};

/// Why a TRIP-RTD trial ended as it did (DESIGN.md §7). Only kFellPlanned — the planned knee
/// applied on time, and the body fell — makes a plan unsound. kFellNominal: the knee was
/// nominal or the fallback (no recovery plan applied); kTransport: the plan reached the knee
/// late or not at all, or the lockstep failed (a deployment's cause; never in process).
enum class TrialCause { kRecovered, kFellPlanned, kFellNominal, kTransport };
inline constexpr TrialCause kTrialCauses[] = {TrialCause::kRecovered, TrialCause::kFellPlanned,
                                              TrialCause::kFellNominal, TrialCause::kTransport};
/// "recovered", "fell_planned", "fell_nominal_or_fallback", "transport" (the reports' keys).
std::string_view ToString(TrialCause cause);

/// One trial as a backend ran it.
struct TrialRun {
  TrialCause cause = TrialCause::kFellPlanned;
  std::string failure;  ///< why, unless recovered
  /// The stumble step's heel strike in X_T's coordinates (LandingPoint), when it had one.
  std::optional<targetset::Point2> landing;
  bool recovered() const { return cause == TrialCause::kRecovered; }
};

struct Trial {
  double k_h = 0;
  bool audit = false;  ///< an audit sample (else one of the sampled k_h)
  bool trip_rtd_recovered = false;
  TrialCause cause = TrialCause::kFellPlanned;  ///< of the TRIP-RTD run
  bool nominal_recovered = false;               ///< only simulated for the sampled k_h
  std::string failure;                          ///< of the TRIP-RTD run, if it did not recover
  /// Where the TRIP-RTD run's stumble step landed against X_T and X_R(k_p*; K̄h) (landing.h);
  /// none when it fell before its heel strike or its backend could not say.
  std::optional<Landing> landing;
};

struct KhResult {
  int step = 0, k_h_index = 0;
  double step_length = 0;
  reach::Subinterval k_h;
  bool feasible = false;
  int k_p_index = -1;  ///< the subproblem whose answer was used
  double k_p = 0, margin = 0;
  std::vector<planner::PlanStatus> exact_status, ipopt_status;  ///< per K̄p
  std::vector<double> exact_us, ipopt_us;                       ///< per K̄p: reach + X_C + solve
  double exact_total_us = 0, ipopt_total_us = 0;                ///< the 10 in sequence
  int ipopt_outside_exact = 0;  ///< Ipopt answers outside the exact feasible set
  int ipopt_missed = 0;         ///< Ipopt infeasible where the exact set is not (no deadline)
  int ipopt_deadlines = 0;
  /// The planner refused the onset: q0 outside the region the reachable sets are built and
  /// tested for (reach::HeelStrikeReach::CheckOnset); every subproblem kBadInput, not feasible.
  bool refused = false;
  std::string refusal;
  std::vector<Trial> trials;
  bool unsound = false;  ///< feasible, and some k_h fell with the planned knee applied on time
  /// With the heel-strike constraint alone (no constraints over the whole step): some K̄p
  /// feasible. In process only.
  bool feasible_heel_strike_only = false;
  /// Subproblems (of the K̄p) where a constraint over the whole step removed k_p the heel
  /// strike alone allowed: the knee limits, the foot's clearance. In process only.
  int knee_active = 0, clearance_active = 0;
  /// The plan's knee refused by the trials' tracker envelope (KneeTracker::Admit, as
  /// commanded and anchored at the onset): the planner certified it, so this must stay 0.
  int envelope_refusals = 0;
  bool oracle_feasible = false;  ///< some grid k_p recovers every sampled k_h
};

struct ExperimentResult {
  std::vector<KhResult> k_h;
  double wall_time = 0;  ///< [s]
  std::string where = "in process";
};

/// The stumble of one TRIP-RTD trial: the library's human recovering toward k_h, the knee
/// tracking q̃_p(τ; k_p) through θ (tracking::KneeTracker, sampled at in.knee.tick), timed by
/// k_h_model (the middle of K̄h). `in`'s fit and gait must outlive the returned spec.
stumble::StumbleSpec TripRtdStumble(const StepLengthInputs& in, double k_h, double k_h_model,
                                    double k_p);

/// What a trial starts from, beyond its step length's inputs (a held-out human is the
/// trial's in.toe_catch with the variant applied, stumble/human_variant.h).
struct TrialConditions {
  /// The stumble step's start (onset.h's PerturbedStart); none: the gait's fixed point.
  std::optional<biped::BipedState> start;
};

/// TripRtdStumble simulated in this process (the knee applied exactly): recovered, or fell
/// with the planned knee.
TrialRun TrialInProcess(const biped::BipedModel& model, const StepLengthInputs& in, double k_h,
                        double k_p, double k_h_model, const stumble::StumbleRunSettings& run,
                        const TrialConditions& conditions = {});

/// Where the protocol's two online parts run. Empty members mean in this process: the 10
/// subproblems one after another (exact, and Ipopt beside it if settings.ipopt), and the
/// trials' knee tracked by tracking::KneeTracker. The DDS deployment (services/simulator)
/// plugs in the arbiter with its workers, and the knee_tracker in lockstep.
struct ExperimentBackends {
  /// Fills r.feasible, k_p_index, k_p, margin, exact_status, exact_us and exact_total_us for
  /// r.step / r.k_h from the measured onset state (and the Ipopt fields, if it solves with
  /// Ipopt too; r.refused where it refused the onset).
  std::function<void(const StepLengthInputs& in, const biped::BipedState& onset, KhResult* r)> plan;
  /// One TRIP-RTD trial with the plan k_p (the last one planned): how it ended, and why.
  std::function<TrialRun(const StepLengthInputs& in, int step, double k_h, double k_p,
                         double k_h_model, const TrialConditions& conditions)>
      trial;
  std::string where = "in process";  ///< for the report's title
};

/// Runs everything; `progress(done, total)` after every K̄h.
ExperimentResult RunExperiment(const biped::BipedModel& model,
                               const std::vector<StepLengthInputs>& steps,
                               const ExperimentSettings& settings,
                               const std::function<void(int, int)>& progress = {},
                               const ExperimentBackends& backends = {});

/// The constraints over the whole step as RunExperiment plans with them: the knee limits of
/// the trials' tracker envelope (the first step's: one per deployment), settings'
/// obstacles and step_safety. `model` must outlive it.
planner::StepSafety MakeStepSafety(const biped::BipedModel& model,
                                   const std::vector<StepLengthInputs>& steps,
                                   const ExperimentSettings& settings);

/// The in-process planning of one K̄h (the default ExperimentBackends::plan), exposed so the
/// deployment's decisions can be compared with it. A q0 outside the onset region is refused
/// (r.refused, every subproblem kBadInput). `safety` serves settings.safety (ContractViolation
/// if it is asked for and null, or refuses the request).
void PlanInProcess(const reach::HeelStrikeReach& reach, const planner::StepSafety* safety,
                   const StepLengthInputs& in, const biped::Vec5& q0,
                   const ExperimentSettings& settings, KhResult* r);

/// Timing statistics for the reports (nearest-rank median and p99) [the values' unit].
struct Stats {
  double mean = 0, median = 0, p99 = 0, max = 0;
  int count = 0;
};
Stats StatsOf(std::vector<double> values);

/// What the reports print, summed over the K̄h of a result (tools/experiment/report.h writes
/// it beside the paper's numbers).
/// Where the TRIP-RTD trials landed (sampled and audit, of every feasible K̄h). Distances are
/// Euclidean in X_T's plane (m and m per unit τ), as X_T's own facets measure them.
struct LandingSummary {
  int trials = 0;  ///< trials whose stumble step ended in a heel strike
  int in_reach = 0, in_target = 0;
  double max_outside_reach = 0, max_outside_target = 0;  ///< 0 when every landing was inside
  /// fell_planned trials (the unsound ones) that landed inside / outside X_T: inside, X_T's
  /// label was wrong for this human; outside, the plan's guarantee did not hold at heel strike.
  int fell_in_target = 0, fell_outside_target = 0;
  /// |landing − planned| per coordinate (x: p_sw,x − p_com,x [m]; y: v_com,x per unit τ [m]):
  /// the desired trajectory against the trial (fit error of the human, knee tracking error).
  Stats error_x, error_y;
};

struct ExperimentSummary {
  int k_h = 0, feasible = 0, oracle = 0, certified_and_oracle = 0;
  int trials = 0, rtd = 0, nominal = 0;  ///< sampled k_h: trials, TRIP-RTD and nominal successes
  int audits = 0, audit_ok = 0;          ///< audit k_h: trials, successes
  int unsound = 0;                       ///< feasible K̄h with a fall with the planned knee
  int ipopt_outside = 0, ipopt_missed = 0, deadlines = 0;
  /// The constraints over the whole step (in process): K̄h feasible on the heel strike alone,
  /// subproblems where the knee limits / the clearance removed k_p, envelope refusals.
  int feasible_heel_strike_only = 0, knee_active = 0, clearance_active = 0, subproblems = 0;
  int envelope_refusals = 0;
  std::map<TrialCause, int> causes;                ///< every TRIP-RTD trial, sampled and audit
  Stats exact_sub, ipopt_sub, exact_kh, ipopt_kh;  ///< planning time [µs]
  LandingSummary landing;
  int Count(TrialCause cause) const;
  /// Certified K̄h among the oracle-feasible ones (0 without any).
  double CertifiedOverOracle() const;
};
ExperimentSummary Summarise(const ExperimentResult& result);

}  // namespace triprtd::experiment
